// The one place that decides whether a flight may use the plant's sensor models
// (sitl/sensors/): every flying program asks it, for --sensors and for a scenario file's
// [sensors] profile. The onboard estimator is wired (issue 22: firmware/app/nav_input.*): the
// lockstep flights (LockstepFlight: windhover-sim, -campaign; and windhover-pil, whose plant is
// the same PlantNode and whose image takes FlightConfig::nav) send the sensors as DroneCAN
// messages and fly the controller on nav::Ekf, and windhover-replay replays their traces (the
// header's sensors=PROFILE), and windhover-wcet records its stream from such flights. The other
// programs still need the perfect-state snapshot: the two-process drivers (windhover-fc, -plant)
// step on its frames and filter its IDs, and the fault campaign's freeze and sensor-bias act on
// the snapshot's frames. They refuse any profile but
// `ideal` rather than fly something else while claiming real sensors.
#pragma once

#include <cstdint>
#include <string>

#include "sitl/sensors/sensor_params.hpp"

namespace windhover::tools {

inline constexpr bool kOnboardEstimatorWired = true;

/// How a program flies its scenario.
enum class SensorFlight : std::uint8_t {
  kLockstep,  ///< lockstep with the plant's PlantNode (in process, or the image in PIL): real sensors fly
  kOther,     ///< two processes, the fault campaign: ideal only
};

/// Empty when a flight may use the profile, otherwise the one-line reason.
inline std::string sensor_profile_refusal(sitl::SensorProfile p,
                                          SensorFlight how = SensorFlight::kLockstep) {
  if (p == sitl::SensorProfile::kIdeal) return {};
  if (kOnboardEstimatorWired && how == SensorFlight::kLockstep) return {};
  if (kOnboardEstimatorWired) {
    return "sensor profile \"" + std::string(sitl::name(p)) +
           "\" is refused by this program: real sensors fly only in windhover-sim, "
           "windhover-campaign, windhover-pil and windhover-wcet, and replay in windhover-replay "
           "(the two-process drivers and the fault campaign still need the snapshot frames, "
           "docs/estimator.md)";
  }
  return "sensor profile \"" + std::string(sitl::name(p)) +
         "\" is refused: the onboard estimator that would fuse its sensors is not wired yet "
         "(only \"ideal\" flies)";
}

}  // namespace windhover::tools
