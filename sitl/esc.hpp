// The four ESCs: they turn DroneCAN RawCommand values into rotor speeds and stop the motors
// when commands stop arriving (command timeout, 200 ms as in ArduPilot's and Sapog's ESC
// firmware).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/control/mixer.hpp"
#include "firmware/control/vehicle.hpp"

namespace windhover::sitl {

inline constexpr std::uint64_t kEscTimeout_us = 200'000;

class EscBank {
 public:
  EscBank(const control::VehicleParams& vehicle, std::uint64_t timeout_us = kEscTimeout_us) noexcept
      : omega_max_radps_(vehicle.omega_max_radps),
        reversible_(vehicle.reversible_rotors),
        timeout_us_(timeout_us) {}

  /// A RawCommand for `count` motors (1..4) received at now_us.
  void command(const std::array<std::int16_t, 4>& cmd, std::uint8_t count, std::uint64_t now_us) noexcept;

  /// Rotor speeds at now_us [rad/s]: zero before the first command and after a timeout.
  [[nodiscard]] control::RotorSpeeds output(std::uint64_t now_us) noexcept;

  [[nodiscard]] std::uint64_t commands() const noexcept { return commands_; }
  [[nodiscard]] std::uint64_t timeouts() const noexcept { return timeouts_; }
  [[nodiscard]] bool timed_out() const noexcept { return timed_out_; }

 private:
  double omega_max_radps_;
  bool reversible_;
  std::uint64_t timeout_us_;
  control::RotorSpeeds omega_{};
  std::uint64_t last_command_us_ = 0;
  bool have_command_ = false;
  bool timed_out_ = false;
  std::uint64_t commands_ = 0;
  std::uint64_t timeouts_ = 0;  ///< transitions into the timed-out state
};

}  // namespace windhover::sitl
