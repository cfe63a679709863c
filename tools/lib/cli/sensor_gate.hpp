// The one place that decides whether a flight may use the plant's sensor models
// (sitl/sensors/): every flying program asks it, for --sensors and for a scenario file's
// [sensors] profile. The onboard estimator is wired (issue 22: firmware/app/nav_input.*): the
// lockstep flights (LockstepFlight: windhover-sim, -campaign, -faults; and windhover-pil, whose
// plant is the same PlantNode and whose image takes FlightConfig::nav) send the sensors as
// DroneCAN messages and fly the controller on nav::Ekf, windhover-replay replays their traces
// (the header's sensors=PROFILE), and windhover-wcet records its stream from such flights. The
// fault campaign flies the sensor models' own faults there (sitl/fault_spec.hpp; its freeze and
// sensor-bias, which act on the snapshot's frames, are refused on real sensors by
// sitl::sensor_fault_refusal). The two-process drivers fly them in lockstep on the in-memory bus
// (FcDriverSettings::real_sensors: the truth pair closes the tick, SIM_TICK_DONE answers it;
// tests/tools/canproc, bit-exact), but over vcan the fc's commands still part from
// windhover-sim's after a few hundred ticks (docs/socketcan.md "Real sensors"), so windhover-fc
// and -plant stay closed: they refuse any profile but `ideal` rather than fly something else
// while claiming real sensors.
#pragma once

#include <cstdint>
#include <string>

#include "sitl/sensors/sensor_params.hpp"

namespace windhover::tools {

inline constexpr bool kOnboardEstimatorWired = true;

/// How a program flies its scenario.
enum class SensorFlight : std::uint8_t {
  kLockstep,  ///< lockstep with the plant's PlantNode (in process, or the image in PIL): real sensors fly
  kOther,     ///< two processes (windhover-fc, -plant): ideal only
};

/// Empty when a flight may use the profile, otherwise the one-line reason.
inline std::string sensor_profile_refusal(sitl::SensorProfile p,
                                          SensorFlight how = SensorFlight::kLockstep) {
  if (p == sitl::SensorProfile::kIdeal) return {};
  if (kOnboardEstimatorWired && how == SensorFlight::kLockstep) return {};
  if (kOnboardEstimatorWired) {
    return "sensor profile \"" + std::string(sitl::name(p)) +
           "\" is refused by this program: real sensors fly only in windhover-sim, "
           "windhover-campaign, windhover-faults, windhover-pil and windhover-wcet, and replay in "
           "windhover-replay (the two-process drivers still need the snapshot frames, "
           "docs/estimator.md)";
  }
  return "sensor profile \"" + std::string(sitl::name(p)) +
         "\" is refused: the onboard estimator that would fuse its sensors is not wired yet "
         "(only \"ideal\" flies)";
}

}  // namespace windhover::tools
