// The one place that decides whether a flight may use the plant's sensor models
// (sitl/sensors/): every flying program asks it, for --sensors and for a scenario file's
// [sensors] profile. Until the firmware's onboard estimator consumes the sensors (issue 22), a
// flight on any profile but `ideal` would still fly on the perfect state while saying it used
// real sensors, so it is refused. Wiring the estimator in means setting kOnboardEstimatorWired.
#pragma once

#include <string>

#include "sitl/sensors/sensor_params.hpp"

namespace windhover::tools {

inline constexpr bool kOnboardEstimatorWired = false;

/// Empty when a flight may use the profile, otherwise the one-line reason.
inline std::string sensor_profile_refusal(sitl::SensorProfile p) {
  if (kOnboardEstimatorWired || p == sitl::SensorProfile::kIdeal) return {};
  return "sensor profile \"" + std::string(sitl::name(p)) +
         "\" is refused: the onboard estimator that would fuse its sensors is not wired yet "
         "(only \"ideal\" flies)";
}

}  // namespace windhover::tools
