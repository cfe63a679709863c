#include "child_process.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace windhover::testing {

Child::Child(const std::vector<std::string>& argv, const std::filesystem::path& out,
             const std::filesystem::path& err, const std::filesystem::path& cwd)
    : out_(out), err_(err) {
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0) _exit(126);
    dup2(o, 1);
    dup2(e, 2);
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
    execvp(args[0], args.data());  // a bare name (candump) is looked up in PATH
    _exit(127);
  }
}

Child::~Child() {
  if (pid_ > 0 && !reaped_) {
    ::kill(pid_, SIGKILL);
    waitpid(pid_, &status_, 0);
  }
}

int Child::wait(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!reaped_) {
    const pid_t r = waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      break;
    }
    if (std::chrono::steady_clock::now() >= until) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (WIFEXITED(status_)) return WEXITSTATUS(status_);
  if (WIFSIGNALED(status_)) return 128 + WTERMSIG(status_);
  return -1;
}

void Child::signal(int sig) const {
  if (pid_ > 0 && !reaped_) ::kill(pid_, sig);
}

bool Child::running() { return wait(std::chrono::milliseconds(0)) == -1; }

std::string Child::out() const { return slurp(out_); }
std::string Child::err() const { return slurp(err_); }

bool Child::wait_for_stderr(const std::string& text, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (err().find(text) != std::string::npos) return true;
    if (!running() || std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

Report::~Report() {
  const std::string line = text_.str();
  std::fputs(line.c_str(), stdout);
  std::fflush(stdout);
  if (const char* p = std::getenv("WINDHOVER_VCAN_REPORT"); p != nullptr) {
    std::ofstream(p, std::ios::app) << line;
  }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

namespace {

struct ScratchDir {
  std::filesystem::path path;
  bool suite_wide;
};

std::vector<ScratchDir>& scratch_dirs() {
  static std::vector<ScratchDir> dirs;
  return dirs;
}

void release(bool suite_wide, bool passed) {
  auto& dirs = scratch_dirs();
  for (auto it = dirs.begin(); it != dirs.end();) {
    if (it->suite_wide != suite_wide) {
      ++it;
      continue;
    }
    if (passed) {
      std::error_code ec;
      std::filesystem::remove_all(it->path, ec);
    } else {
      std::printf("kept for inspection: %s\n", it->path.c_str());
    }
    it = dirs.erase(it);
  }
}

const char* report_path() { return std::getenv("WINDHOVER_VCAN_REPORT"); }

class ScratchCleaner final : public ::testing::EmptyTestEventListener {
  void OnTestProgramStart(const ::testing::UnitTest&) override {
    const char* p = report_path();
    if (p == nullptr) return;
    std::ofstream f(p, std::ios::trunc);
    f << "vcan measurements, one run, "
      << (std::getenv("WINDHOVER_UNDER_UML") != nullptr ? "inside user-mode Linux (tools/uml/run-in-uml.sh)"
                                                        : "directly on the host's CAN interface")
      << ":\n";
  }
  void OnTestEnd(const ::testing::TestInfo& info) override { release(false, info.result()->Passed()); }
  void OnTestSuiteEnd(const ::testing::TestSuite& suite) override { release(true, suite.Passed()); }
};

// Registered before main() runs the tests (gtest takes ownership of the listener).
const bool g_cleaner_installed = [] {
  ::testing::UnitTest::GetInstance()->listeners().Append(new ScratchCleaner);
  return true;
}();

}  // namespace

std::filesystem::path test_dir(const std::string& name, bool suite_wide) {
  auto base = std::filesystem::temp_directory_path() /
                    ("windhover-vcan-" + std::to_string(getpid()) + "-" + name);
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  scratch_dirs().push_back({base, suite_wide});
  return base;
}

int run(const std::vector<std::string>& argv, const std::filesystem::path& out,
        const std::filesystem::path& err, std::chrono::milliseconds timeout) {
  Child c(argv, out, err);
  return c.wait(timeout);
}

}  // namespace windhover::testing
