// Starting the project's programs from a test: fork/exec with stdout and stderr to files, so a
// test can wait for a line (readiness), kill with a signal and read the output afterwards.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

namespace windhover::testing {

class Child {
 public:
  /// Starts argv[0] (a path, or a name looked up in PATH) with argv; stdout and stderr go to the given files; cwd if not empty.
  Child(const std::vector<std::string>& argv, const std::filesystem::path& out,
        const std::filesystem::path& err, const std::filesystem::path& cwd = {});
  ~Child();  // kills (SIGKILL) and reaps a child still running
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  /// Exit status, or 128 + signal number; -1 if it did not end within timeout.
  int wait(std::chrono::milliseconds timeout);
  void signal(int sig) const;
  [[nodiscard]] bool running();
  [[nodiscard]] std::string out() const;
  [[nodiscard]] std::string err() const;
  /// Polls the stderr file until it contains text; false on timeout or when the child ended.
  bool wait_for_stderr(const std::string& text, std::chrono::milliseconds timeout);

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
  std::filesystem::path out_, err_;
};

std::string slurp(const std::filesystem::path& p);

/// A measurement line for people: printed, and appended to $WINDHOVER_VCAN_REPORT when set
/// (CTest sets it; tools/test.sh prints the file, since CTest hides a passing test's output).
class Report {
 public:
  Report() = default;
  Report(const Report&) = delete;
  Report& operator=(const Report&) = delete;
  ~Report();
  template <typename T>
  Report& operator<<(const T& v) {
    text_ << v;
    return *this;
  }

 private:
  std::ostringstream text_;
};

/// A fresh directory under the temp dir. It is removed when the test (suite_wide: the test
/// suite) passes, and kept, with its path printed, for inspection when it fails.
std::filesystem::path test_dir(const std::string& name, bool suite_wide = false);

/// Runs argv to completion (timeout), returns exit status (128 + signal), output in files.
int run(const std::vector<std::string>& argv, const std::filesystem::path& out,
        const std::filesystem::path& err, std::chrono::milliseconds timeout);

}  // namespace windhover::testing
