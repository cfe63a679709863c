// The replay's target on a microcontroller: the flight image (firmware/image, built by the
// cortex-m7 preset) in QEMU, fed each tick's frames as SLCAN lines over its UART in lockstep
// (tools/lib/pil/image_link.hpp), its rotor commands read back from the same link.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "tools/lib/pil/image_link.hpp"
#include "tools/lib/replay/replay.hpp"

namespace windhover::tools {

class ImageTarget final : public ReplayTarget {
 public:
  /// qemu.image_args are set from config.
  ImageTarget(const app::FlightConfig& config, QemuOptions qemu, double tick_timeout_s);

  bool start(std::string& error) override;
  bool step(const std::vector<hal::ReceivedFrame>& in, std::vector<hal::CanFrame>& sent,
            std::string& error) override;
  bool finish(app::FlightCounters& counters, std::string& error) override;

  /// Error frames of the trace, which SLCAN cannot carry: not delivered (the host's flight
  /// task counts them as foreign frames and uses none).
  [[nodiscard]] std::uint64_t undelivered_error_frames() const noexcept { return undelivered_; }
  /// Most frames delivered in one tick (the image's SLCAN receive ring holds 32).
  [[nodiscard]] std::size_t largest_burst() const noexcept { return largest_burst_; }
  /// The image's closing report (after finish()).
  [[nodiscard]] const std::map<std::string, std::uint64_t>& image_counters() const noexcept {
    return link_.counters();
  }
  [[nodiscard]] double wall_time_s() const noexcept { return wall_s_; }
  [[nodiscard]] const QemuOptions& qemu() const noexcept { return qemu_; }

 private:
  QemuOptions qemu_;
  double tick_timeout_s_;
  ImageLink link_;
  std::vector<hal::CanFrame> burst_;
  std::uint64_t undelivered_ = 0;
  std::size_t largest_burst_ = 0;
  double wall_s_ = 0.0;
  double started_s_ = 0.0;
};

}  // namespace windhover::tools
