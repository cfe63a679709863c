#include "tools/lib/pil/qemu_process.hpp"

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

namespace windhover::tools {

QemuProcess::~QemuProcess() {
  if (fd_ >= 0) ::close(fd_);
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
  }
  if (!dir_.empty()) {
    std::remove((dir_ + "/uart").c_str());
    std::remove((dir_ + "/qemu.log").c_str());
    ::rmdir(dir_.c_str());
  }
}

bool QemuProcess::start(const QemuOptions& opt, std::string& error) {
  char tmpl[] = "/tmp/windhover-pil.XXXXXX";
  if (::mkdtemp(tmpl) == nullptr) {
    error = std::string("cannot create a scratch directory: ") + std::strerror(errno);
    return false;
  }
  dir_ = tmpl;
  const std::string sock = dir_ + "/uart";
  std::string semi = "enable=on,target=native,arg=windhover-fw";
  for (const std::string& a : opt.image_args) semi += ",arg=" + a;
  std::vector<std::string> argv = {opt.qemu, "-M", opt.board, "-display", "none", "-monitor", "none",
                                   "-serial", "unix:" + sock + ",server=on,wait=on",
                                   "-semihosting-config", semi, "-kernel", opt.image};
  if (opt.icount_shift >= 0) {
    argv.insert(argv.end(), {"-icount", "shift=" + std::to_string(opt.icount_shift) +
                                            (opt.icount_sleep ? ",sleep=on" : ",sleep=off") +
                                            (opt.icount_align ? ",align=on" : "")});
  }
  const std::string log = dir_ + "/qemu.log";
  pid_ = ::fork();
  if (pid_ < 0) {
    error = std::string("fork: ") + std::strerror(errno);
    return false;
  }
  if (pid_ == 0) {
    const int out = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int in = ::open("/dev/null", O_RDONLY);
    if (out >= 0) {
      ::dup2(out, 1);
      ::dup2(out, 2);
    }
    if (in >= 0) ::dup2(in, 0);
    std::vector<char*> cargv;
    for (std::string& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    ::execvp(cargv[0], cargv.data());
    std::fprintf(stderr, "cannot run %s: %s\n", cargv[0], std::strerror(errno));
    std::_Exit(127);
  }
  // QEMU creates the socket and waits for this connection before it starts the guest.
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, sock.c_str(), sizeof addr.sun_path - 1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      error = "QEMU exited at start: " + output();
      return false;
    }
    fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
    if (fd_ >= 0 && ::connect(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
      ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
      return true;
    }
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  error = "QEMU's UART socket did not come up: " + output();
  return false;
}

int QemuProcess::wait(double timeout_s) {
  if (pid_ <= 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      pid_ = -1;
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool QemuProcess::exited(int& code) {
  if (pid_ <= 0) return true;
  int status = 0;
  if (::waitpid(pid_, &status, WNOHANG) != pid_) return false;
  pid_ = -1;
  code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return true;
}

std::string QemuProcess::output() const {
  std::ifstream in(dir_ + "/qemu.log");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace windhover::tools
