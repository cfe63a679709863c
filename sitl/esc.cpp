#include "sitl/esc.hpp"


namespace windhover::sitl {

void EscBank::command(const std::array<std::int16_t, 4>& cmd, std::uint8_t count,
                      std::uint64_t now_us) noexcept {
  for (std::size_t i = 0; i < 4 && i < count; ++i) {
    double w = static_cast<double>(cmd[i]) / EscParams::kEscFullScale * full_scale_radps_;
    if (!reversible_ && w < 0.0) w = 0.0;  // an ESC that cannot reverse clamps to 0
    omega_[i] = w;
  }
  last_command_us_ = now_us;
  have_command_ = true;
  timed_out_ = false;
  ++commands_;
}

RotorSpeeds EscBank::output(std::uint64_t now_us) noexcept {
  if (!have_command_) return {};
  const std::uint64_t age_us = now_us >= last_command_us_ ? now_us - last_command_us_ : 0;
  if (age_us >= timeout_us_) {
    if (!timed_out_) ++timeouts_;
    timed_out_ = true;
    omega_ = {};
  }
  return omega_;
}

}  // namespace windhover::sitl
