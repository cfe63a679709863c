// QEMU running a firmware image, its UART0 on a Unix socket (the SLCAN link), its semihosting
// output (start-up and exit reports) in a file.
#pragma once

#include <string>
#include <vector>

#include <sys/types.h>

namespace windhover::tools {

struct QemuOptions {
  std::string qemu = "qemu-system-arm";
  std::string board = "mps2-an500";
  std::string image;
  std::vector<std::string> image_args;  ///< the image's command line (image_config.hpp)
  int icount_shift = -1;                ///< -icount shift=N,sleep=off; < 0: off
  /// With icount: sleep=on (an idle guest's virtual clock follows the host's; real-time runs)
  /// instead of sleep=off (it jumps to the next timer: deterministic, faster than real time).
  bool icount_sleep = false;
  bool icount_align = false;  ///< with icount: align=on (QEMU holds a guest that runs ahead)
};

class QemuProcess {
 public:
  QemuProcess() = default;
  QemuProcess(const QemuProcess&) = delete;
  QemuProcess& operator=(const QemuProcess&) = delete;
  ~QemuProcess();

  /// Starts QEMU and connects to its UART; false with error set if either fails.
  bool start(const QemuOptions& opt, std::string& error);
  /// The connected UART socket (non-blocking).
  [[nodiscard]] int fd() const noexcept { return fd_; }
  /// Waits up to timeout_s for QEMU to exit; its exit code, or -1 (then it is killed).
  int wait(double timeout_s);
  /// True once QEMU has exited (code: its exit code, -1 if killed by a signal); never blocks.
  bool exited(int& code);
  /// What QEMU and the image printed (semihosting reports, QEMU's own errors).
  [[nodiscard]] std::string output() const;

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string dir_;
};

}  // namespace windhover::tools
