// A monotonic time source: the simulated clock of the in-memory bus (hal/mem/sim_clock.hpp)
// and CLOCK_MONOTONIC (hal/socketcan) implement it. Bus backends stamp received frames with
// it and the two-process drivers (tools/lib/canproc) wait on it; the flight task itself takes no
// clock: it counts control periods (one step() per period).
#pragma once

#include <cstdint>

namespace windhover::hal {

class Clock {
 public:
  virtual ~Clock() = default;
  /// Monotonic time [us].
  [[nodiscard]] virtual std::uint64_t now_us() const noexcept = 0;
};

}  // namespace windhover::hal
