// The flight image in QEMU as a lockstep CAN node: start it with a flight configuration, then
// per tick send it a burst of frames as SLCAN lines ended by the poll "A"; it runs one control
// step and answers with the frames it sent, ended by "A". "C" closes it: the image prints its
// counters (one "windhover-fw: closed key=value..." line on semihosting) and exits with 0.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hal/can_frame.hpp"
#include "tools/lib/pil/qemu_process.hpp"

namespace windhover::tools {

class ImageLink {
 public:
  /// Starts QEMU with options (image, board, image_args); false with error set on failure.
  bool start(const QemuOptions& options, std::string& error);
  /// One lockstep tick: in as SLCAN lines, then "A"; out: every frame the image answered with
  /// before its "A". false with error set (the image's output appended) on a timeout, a closed
  /// link or a frame SLCAN cannot carry.
  bool tick(const std::vector<hal::CanFrame>& in, std::vector<hal::CanFrame>& out, double timeout_s,
            std::string& error);
  /// Free running (windhover-pil --realtime): writes text as it is (SLCAN lines, "O\r").
  bool send_text(const std::string& text, double timeout_s, std::string& error);
  /// Free running: waits up to timeout_s for bytes from the image, reads all there are and
  /// appends each completed line (without its CR) to lines. false with error set when the link
  /// closed or failed; a timeout is no error (no line added).
  bool read_lines(double timeout_s, std::vector<std::string>& lines, std::string& error);
  /// Sends "C" and waits for the image to exit; false unless it exited with 0 and reported.
  bool close(double timeout_s, std::string& error);

  /// The counters of the image's closing report (after close()).
  [[nodiscard]] const std::map<std::string, std::uint64_t>& counters() const noexcept { return counters_; }
  /// SLCAN lines from the image that did not decode (each is also an error of tick()).
  [[nodiscard]] std::uint64_t malformed_lines() const noexcept { return malformed_; }
  /// What QEMU and the image printed (semihosting).
  [[nodiscard]] std::string output() const { return qemu_.output(); }

 private:
  bool write_all(const std::string& s, double timeout_s, std::string& error);
  bool next_line(std::string& line, double timeout_s, std::string& error);

  QemuProcess qemu_;
  std::string rx_;
  std::map<std::string, std::uint64_t> counters_;
  std::uint64_t malformed_ = 0;
};

/// The key=value counters of the image's "windhover-fw: closed ..." line in output (empty if
/// there is none).
std::map<std::string, std::uint64_t> image_close_counters(const std::string& output);

}  // namespace windhover::tools
