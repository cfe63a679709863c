// Simulated clock for lockstep runs: time moves only when the harness says so.
#pragma once

#include <cstdint>

#include "hal/clock.hpp"

namespace windhover::hal {

class SimClock final : public Clock {
 public:
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return now_us_; }
  void advance_us(std::uint64_t dt_us) noexcept { now_us_ += dt_us; }
  void set_us(std::uint64_t t_us) noexcept { now_us_ = t_us; }

 private:
  std::uint64_t now_us_ = 0;
};

}  // namespace windhover::hal
