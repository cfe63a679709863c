// What a flight is: trajectory, disturbances, estimator, seed, duration, and two vehicles:
// the one the firmware believes it flies (controller and estimators' nominal values) and the
// one the plant really is. By default both are the paper's Table 1. Both sides of a flight are
// built from it: the flight task (flight_config, here: firmware only) and the plant (PlantRig,
// tools/lib/runner/plant_rig.hpp), so windhover-fc builds its half without linking the plant.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "firmware/app/flight_config.hpp"
#include "firmware/control/vehicle.hpp"
#include "firmware/estimation/bootstrap.hpp"
#include "firmware/estimation/mode.hpp"
#include "firmware/estimation/schedule.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "sitl/airframe.hpp"
#include "sitl/fault_spec.hpp"
#include "sitl/payload.hpp"
#include "sitl/plant.hpp"  // SensorNoise
#include "sitl/wind_profile.hpp"

namespace windhover::tools {

/// Estimator settings a scenario may override; unset ones follow the believed vehicle (mass
/// bounds 0.5 m .. 4 m, rate limit m per tick) or the bank's defaults.
struct EstimatorSettings {
  std::optional<double> mass_min_kg, mass_max_kg, mass_step_kg;
  std::optional<double> dist_max_mps2, dist_step_mps2;
  std::optional<int> collect_ticks, batch_units_per_tick;
  /// The learning's schedule (estimation/schedule.hpp; unset: the default, period), then the
  /// offline training's cut and packing and the shared online trial bound, each overriding the
  /// schedule's own (nn::BatchSchedule, BankConfig::online_trials_per_tick; docs/timing.md).
  std::optional<estimation::Schedule> schedule;
  std::optional<int> batch_rows, batch_trial_rows, batch_factor_macs, online_trials_per_tick;
  std::optional<long> batch_tick_budget;
  bool mass_handover = true;  ///< app::FlightConfig::mass_handover
  /// neuro: what covers the networks' collection (estimation/bootstrap.hpp; BankConfig::bootstrap)
  estimation::Bootstrap bootstrap = estimation::kDefaultBootstrap;
};

struct Scenario {
  trajectory::Path trajectory = trajectory::Kind::kHelicalLemniscate;
  sitl::PayloadParams payload = sitl::PayloadProfile::kStep;
  sitl::WindParams wind = sitl::WindProfile::kNone;  ///< its seed is ignored: Scenario::seed
  estimation::Mode estimator = estimation::Mode::kNominal;
  std::uint64_t seed = 1;   ///< the wind noise and the neural networks' initial weights
  double duration_s = 15.0;
  control::VehicleParams vehicle{};  ///< what the firmware believes
  sitl::Airframe plant{};            ///< what the plant is
  control::CascadeGains gains{};     ///< Table 2
  EstimatorSettings estimator_settings{};
  sitl::SensorNoise sensor_noise{};  ///< its seed is ignored: derived from Scenario::seed
  sitl::SensorSuiteParams sensors{};  ///< [sensors] profile and overrides; seed from Scenario::seed
  std::vector<sitl::FaultSpec> faults;  ///< injected on the flight task's link (seeded by seed)
};

/// The plant's airframe equal to a believed vehicle (the default true plant of a scenario).
sitl::Airframe airframe_of(const control::VehicleParams& vehicle) noexcept;

/// Sets both vehicles' ESC kind: reversible (3D) or forward-only.
void set_reversible_escs(Scenario& scenario, bool reversible) noexcept;

/// The flight task's navigation on real sensors for a scenario (enabled unless the sensor
/// profile is ideal); part of flight_config.
app::NavConfig nav_config(const Scenario& scenario);

/// The flight task's configuration for a scenario (the firmware side; windhover-fc uses it too).
app::FlightConfig flight_config(const Scenario& scenario);

/// Number of the last sample: samples k = 0 .. last_tick(scenario), t_k = k Ts.
std::uint64_t last_tick(const Scenario& scenario) noexcept;

}  // namespace windhover::tools
