// The control period on the microsecond clocks of the HAL (deadlines, simulated time): one
// definition, derived from kTs_s, for every loop that schedules control periods.
#pragma once

#include <cstdint>

#include "firmware/control/vehicle.hpp"

namespace windhover::control {

inline constexpr std::uint64_t kTs_us = static_cast<std::uint64_t>(kTs_s * 1e6 + 0.5);
static_assert(kTs_us == 10'000, "Ts = 10 ms (paper, section 4)");

}  // namespace windhover::control
