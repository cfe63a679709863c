#include "tools/lib/scenario/scenario.hpp"

#include <cmath>

namespace windhover::tools {

app::NavConfig nav_config(const Scenario& sc) {
  // What a vehicle on these sensors is configured with: armed at rest where the plant starts,
  // and the site's facts (the earth field the magnetometer model uses, the barometer's
  // reference atmosphere). The sensors themselves say nothing else to the firmware.
  app::NavConfig n;
  n.enabled = sc.sensors.any();
  const sitl::State start = sitl::PlantConfig{}.initial;
  for (std::size_t i = 0; i < 3; ++i) {
    n.init_pos_m[i] = static_cast<Real>(start.pos_m[i]);
    n.init_att_rad[i] = static_cast<Real>(start.att_rad[i]);
  }
  const sitl::MagParams& m = sc.sensors.mag;
  const double inc = m.inclination_deg * sitl::kDegToRad;
  const double dec = m.declination_deg * sitl::kDegToRad;
  n.earth_field_gauss = {static_cast<Real>(m.field_gauss * std::cos(inc) * std::sin(dec)),
                         static_cast<Real>(m.field_gauss * std::cos(inc) * std::cos(dec)),
                         static_cast<Real>(-m.field_gauss * std::sin(inc))};
  n.baro_reference_pa = static_cast<Real>(sc.sensors.baro.ground_pressure_pa);
  n.baro_reference_k = static_cast<Real>(sc.sensors.baro.temperature_k);
  return n;
}

app::FlightConfig flight_config(const Scenario& sc) {
  app::FlightConfig fcfg;
  fcfg.vehicle = sc.vehicle;
  fcfg.trajectory = sc.trajectory;
  fcfg.estimator = sc.estimator;
  fcfg.gains = sc.gains;
  fcfg.estimators.seed = sc.seed;  // the networks' initial weights
  // The estimators' nominal values are the believed vehicle's.
  estimation::BankConfig& b = fcfg.estimators;
  const EstimatorSettings& es = sc.estimator_settings;
  // A scenario's bounds in kg become factors of the believed mass (the bank keeps no mass of
  // its own); unset, the bank's factors stay (0.5 m, 4 m, m per tick).
  b.vehicle = sc.vehicle;
  const double m = sc.vehicle.mass_kg;
  if (es.mass_min_kg) b.mass_min_factor = *es.mass_min_kg / m;
  if (es.mass_max_kg) b.mass_max_factor = *es.mass_max_kg / m;
  if (es.mass_step_kg) b.mass_step_factor = *es.mass_step_kg / m;
  b.dist_max_mps2 = es.dist_max_mps2.value_or(b.dist_max_mps2);
  b.dist_step_mps2 = es.dist_step_mps2.value_or(b.dist_step_mps2);
  fcfg.mass_handover = es.mass_handover;
  b.bootstrap = es.bootstrap;
  b.collect_ticks = es.collect_ticks.value_or(b.collect_ticks);
  if (es.schedule) estimation::apply_schedule(b, *es.schedule);
  b.batch_units_per_tick = es.batch_units_per_tick.value_or(b.batch_units_per_tick);
  b.batch_schedule.accumulate_rows = es.batch_rows.value_or(b.batch_schedule.accumulate_rows);
  b.batch_schedule.trial_rows = es.batch_trial_rows.value_or(b.batch_schedule.trial_rows);
  b.batch_schedule.factor_macs = es.batch_factor_macs.value_or(b.batch_schedule.factor_macs);
  b.batch_schedule.tick_budget = es.batch_tick_budget.value_or(b.batch_schedule.tick_budget);
  b.online_trials_per_tick = es.online_trials_per_tick.value_or(b.online_trials_per_tick);
  fcfg.nav = nav_config(sc);
  return fcfg;
}

sitl::Airframe airframe_of(const control::VehicleParams& v) noexcept {
  sitl::Airframe a;
  a.mass_kg = v.mass_kg;
  a.arm_m = v.arm_m;
  a.thrust_coeff_Ns2 = v.thrust_coeff_Ns2;
  a.drag_coeff_Nms2 = v.drag_coeff_Nms2;
  a.ixx_kgm2 = v.ixx_kgm2;
  a.iyy_kgm2 = v.iyy_kgm2;
  a.izz_kgm2 = v.izz_kgm2;
  a.esc.full_scale_radps = v.omega_max_radps;
  a.esc.reversible = v.reversible_rotors;
  return a;
}

void set_reversible_escs(Scenario& sc, bool reversible) noexcept {
  sc.vehicle.reversible_rotors = reversible;
  sc.plant.esc.reversible = reversible;
}

std::uint64_t last_tick(const Scenario& sc) noexcept {
  return static_cast<std::uint64_t>(std::llround(sc.duration_s / control::kTs_s));
}

}  // namespace windhover::tools
