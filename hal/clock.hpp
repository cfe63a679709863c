// Monotonic time source injected into the flight task.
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
