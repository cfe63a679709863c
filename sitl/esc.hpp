// The four ESCs: they turn DroneCAN RawCommand values into rotor speeds (their own scaling,
// EscParams: c / 8191 of full scale) and stop the motors when commands stop arriving (command
// timeout, 200 ms as in ArduPilot's and Sapog's ESC firmware).
#pragma once

#include <array>
#include <cstdint>

#include "sitl/airframe.hpp"
#include "sitl/rotor_map.hpp"

namespace windhover::sitl {

inline constexpr std::uint64_t kEscTimeout_us = 200'000;

class EscBank {
 public:
  explicit EscBank(const EscParams& esc, std::uint64_t timeout_us = kEscTimeout_us) noexcept
      : full_scale_radps_(esc.full_scale_radps),
        reversible_(esc.reversible),
        timeout_us_(timeout_us) {}

  /// A RawCommand for `count` motors (1..4) received at now_us.
  void command(const std::array<std::int16_t, 4>& cmd, std::uint8_t count, std::uint64_t now_us) noexcept;

  /// Rotor speeds at now_us [rad/s]: zero before the first command and after a timeout.
  [[nodiscard]] RotorSpeeds output(std::uint64_t now_us) noexcept;

  [[nodiscard]] std::uint64_t commands() const noexcept { return commands_; }
  [[nodiscard]] std::uint64_t timeouts() const noexcept { return timeouts_; }
  [[nodiscard]] bool timed_out() const noexcept { return timed_out_; }

 private:
  double full_scale_radps_;
  bool reversible_;
  std::uint64_t timeout_us_;
  RotorSpeeds omega_{};
  std::uint64_t last_command_us_ = 0;
  bool have_command_ = false;
  bool timed_out_ = false;
  std::uint64_t commands_ = 0;
  std::uint64_t timeouts_ = 0;  ///< transitions into the timed-out state
};

}  // namespace windhover::sitl
