#include "tools/lib/pil/image_link.hpp"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <thread>

#include <poll.h>
#include <time.h>
#include <unistd.h>

#include "hal/slcan/slcan_codec.hpp"

namespace windhover::tools {

namespace {

/// QEMU's and the image's output in an error line: its first line only (one line per error,
/// docs/cli.md); windhover-pil --verbose prints all of it.
std::string first_line(const std::string& text) {
  std::string line = text.substr(0, text.find('\n'));
  if (line.size() > 160) line = line.substr(0, 160) + "...";
  return line.empty() ? "(none)" : line;
}

}  // namespace

bool ImageLink::start(const QemuOptions& options, std::string& error) {
  return qemu_.start(options, error);
}

bool ImageLink::write_all(const std::string& s, double timeout_s, std::string& error) {
  std::size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(qemu_.fd(), s.data() + done, s.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      error = std::string("UART write: ") + std::strerror(errno);
      return false;
    }
    pollfd p{qemu_.fd(), POLLOUT, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) {
      error = "UART write timed out after " + std::to_string(timeout_s) + " s";
      return false;
    }
  }
  return true;
}

bool ImageLink::next_line(std::string& line, double timeout_s, std::string& error) {
  for (;;) {
    const std::size_t cr = rx_.find('\r');
    if (cr != std::string::npos) {
      line = rx_.substr(0, cr);
      rx_.erase(0, cr + 1);
      if (!line.empty() && line.front() == '\n') line.erase(0, 1);
      return true;
    }
    pollfd p{qemu_.fd(), POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) {
      error = "the image did not answer within " + std::to_string(timeout_s) + " s";
      return false;
    }
    char tmp[4096];
    const ssize_t n = ::read(qemu_.fd(), tmp, sizeof tmp);
    if (n == 0) {
      error = "the image closed its UART";
      return false;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      error = std::string("UART read: ") + std::strerror(errno);
      return false;
    }
    rx_.append(tmp, static_cast<std::size_t>(n));
  }
}

bool ImageLink::tick(const std::vector<hal::CanFrame>& in, std::vector<hal::CanFrame>& out,
                     double timeout_s, std::string& error) {
  out.clear();
  std::string burst;
  for (const hal::CanFrame& f : in) {
    hal::slcan::LineBuffer line{};
    const std::size_t n = hal::slcan::encode(f, line);
    if (n == 0) {
      char id[12];
      std::snprintf(id, sizeof id, "0x%X", static_cast<unsigned>(f.id));
      error = std::string("a frame SLCAN cannot carry (id ") + id + ", an error frame?)";
      return false;
    }
    burst.append(line.data(), n);
  }
  burst += "A\r";
  if (!write_all(burst, timeout_s, error)) {
    error += "; image output: " + first_line(output());
    return false;
  }
  for (;;) {
    std::string line;
    if (!next_line(line, timeout_s, error)) {
      error += "; image output: " + first_line(output());
      return false;
    }
    if (line == "A") return true;
    if (line.empty()) continue;
    hal::CanFrame f;
    if (hal::slcan::decode(line, f) != hal::slcan::DecodeStatus::kOk) {
      ++malformed_;
      error = "malformed SLCAN line from the image: '" + line + "'";
      return false;
    }
    out.push_back(f);
  }
}

bool ImageLink::send_text(const std::string& text, double timeout_s, std::string& error) {
  if (write_all(text, timeout_s, error)) return true;
  error += "; image output: " + first_line(output());
  return false;
}

bool ImageLink::read_lines(double timeout_s, std::vector<std::string>& lines, std::string& error) {
  pollfd p{qemu_.fd(), POLLIN, 0};
  const double wait_s = timeout_s > 0.0 ? timeout_s : 0.0;
  timespec wait{};
  wait.tv_sec = static_cast<time_t>(wait_s);
  wait.tv_nsec = static_cast<long>((wait_s - static_cast<double>(wait.tv_sec)) * 1e9);
  const int ready = ::ppoll(&p, 1, &wait, nullptr);
  if (ready < 0 && errno != EINTR) {
    error = std::string("UART poll: ") + std::strerror(errno);
    return false;
  }
  for (;;) {
    char tmp[4096];
    const ssize_t n = ::read(qemu_.fd(), tmp, sizeof tmp);
    if (n == 0) {
      error = "the image closed its UART; image output: " + first_line(output());
      return false;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      if (errno == EINTR) continue;
      error = std::string("UART read: ") + std::strerror(errno);
      return false;
    }
    rx_.append(tmp, static_cast<std::size_t>(n));
  }
  for (std::size_t cr; (cr = rx_.find('\r')) != std::string::npos;) {
    std::string line = rx_.substr(0, cr);
    rx_.erase(0, cr + 1);
    if (!line.empty() && line.front() == '\n') line.erase(0, 1);
    if (!line.empty()) lines.push_back(std::move(line));
  }
  return true;
}

bool ImageLink::close(double timeout_s, std::string& error) {
  std::string ignored;
  write_all("C\r", timeout_s, ignored);
  // A free-running image keeps sending until it reads the "C": its UART writes byte by byte,
  // so a host that stopped reading fills QEMU's socket after a few hundred bytes and the image
  // would wait on its transmitter for ever. Read (and drop) what it sends until it exits.
  int rc = -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!qemu_.exited(rc)) {
    if (std::chrono::steady_clock::now() > deadline) {
      rc = qemu_.wait(0.0);
      break;
    }
    pollfd p{qemu_.fd(), POLLIN, 0};
    if (::poll(&p, 1, 10) > 0) {
      char tmp[4096];
      if (::read(qemu_.fd(), tmp, sizeof tmp) <= 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  counters_ = image_close_counters(output());
  if (rc != 0 || counters_.empty()) {
    error = "the image did not close cleanly (QEMU exit code " + std::to_string(rc) + "); image output: " +
            first_line(output());
    return false;
  }
  return true;
}

std::map<std::string, std::uint64_t> image_close_counters(const std::string& output) {
  std::map<std::string, std::uint64_t> c;
  const std::size_t at = output.rfind("windhover-fw: closed");
  if (at == std::string::npos) return c;
  std::istringstream in(output.substr(at, output.find('\n', at) - at));
  std::string tok;
  while (in >> tok) {
    const std::size_t eq = tok.find('=');
    if (eq == std::string::npos) continue;
    c[tok.substr(0, eq)] = std::strtoull(tok.c_str() + eq + 1, nullptr, 10);
  }
  return c;
}

}  // namespace windhover::tools
