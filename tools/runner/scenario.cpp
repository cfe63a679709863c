#include "tools/runner/scenario.hpp"

#include <cmath>
#include <memory>

namespace windhover::tools {

PlantRig::PlantRig(const Scenario& sc) {
  sitl::PlantConfig pcfg;
  pcfg.vehicle = sc.vehicle;
  pcfg.payload = sc.payload;
  pcfg.sensor_noise = sc.sensor_noise;
  pcfg.sensor_noise.seed = sc.seed ^ 0x5E45'0125'0000'0000ULL;  // not the wind's sequence
  sitl::WindModel* air = &calm_;
  if (sc.wind.profile != sitl::WindProfile::kNone) {
    sitl::WindParams wp = sc.wind;
    wp.seed = sc.seed;
    paper_wind_ = std::make_unique<sitl::PaperWind>(wp);
    air = paper_wind_.get();
  }
  plant_ = std::make_unique<sitl::Plant>(pcfg, *air);
}

app::FlightConfig flight_config(const Scenario& sc) {
  app::FlightConfig fcfg;
  fcfg.vehicle = sc.vehicle;
  fcfg.trajectory = sc.trajectory;
  fcfg.estimator = sc.estimator;
  fcfg.gains = sc.gains;
  fcfg.estimators.seed = sc.seed;  // the networks' initial weights
  // The estimators' nominal values are the believed vehicle's; with the paper's vehicle these
  // are the bank's defaults bit for bit (0.26 = m / 2, 2.08 = 4 m, 0.52 = m).
  estimation::BankConfig& b = fcfg.estimators;
  const EstimatorSettings& es = sc.estimator_settings;
  b.nominal_mass_kg = sc.vehicle.mass_kg;
  b.thrust_coeff = sc.vehicle.thrust_coeff_Ns2;
  b.mass_min_kg = es.mass_min_kg.value_or(0.5 * sc.vehicle.mass_kg);
  b.mass_max_kg = es.mass_max_kg.value_or(4.0 * sc.vehicle.mass_kg);
  b.mass_step_kg = es.mass_step_kg.value_or(sc.vehicle.mass_kg);
  b.dist_max_mps2 = es.dist_max_mps2.value_or(b.dist_max_mps2);
  b.dist_step_mps2 = es.dist_step_mps2.value_or(b.dist_step_mps2);
  b.collect_ticks = es.collect_ticks.value_or(b.collect_ticks);
  b.batch_units_per_tick = es.batch_units_per_tick.value_or(b.batch_units_per_tick);
  return fcfg;
}

std::uint64_t last_tick(const Scenario& sc) noexcept {
  return static_cast<std::uint64_t>(std::llround(sc.duration_s / control::kTs_s));
}

// Same construction order as run_scenario: the plant's port is attached first, then the flight
// task's (port order decides delivery order on the bus, hence the trace).
LockstepFlight::LockstepFlight(const Scenario& sc)
    : sc_(sc),
      bus_(clock_),
      plant_port_(bus_.attach()),
      fc_port_(bus_.attach()),
      rig_(sc),
      node_(rig_.plant(), *plant_port_, /*publish_truth=*/true),
      fc_(flight_config(sc), *fc_port_) {}

RunResult LockstepFlight::run(RunObserver* observer, hal::BusObserver* bus_observer) {
  if (ran_) return result_;
  ran_ = true;
  bus_.set_observer(bus_observer);
  sitl::Plant& plant = rig_.plant();
  const std::uint64_t period_us = static_cast<std::uint64_t>(std::llround(control::kTs_s * 1e6));
  const std::uint64_t last = last_tick(sc_);
  MetricsAccumulator acc;
  for (std::uint64_t k = 0;; ++k) {
    clock_.set_us(k * period_us);
    node_.publish();
    TickRecord rec;
    rec.tick = k;
    rec.t_s = static_cast<double>(k) * control::kTs_s;
    rec.state = plant.state();
    rec.reference_m = trajectory::reference_m(sc_.trajectory, rec.t_s);
    rec.truth = plant.truth();
    acc.add(rec.state.pos_m, rec.reference_m);
    if (k == last) {
      if (observer != nullptr) observer->on_tick(rec);
      break;
    }
    fc_.step();
    rec.fc = &fc_.telemetry();
    if (observer != nullptr) observer->on_tick(rec);
    node_.receive();
    node_.advance(clock_.now_us());
  }
  bus_.set_observer(nullptr);
  result_.metrics = acc.result();
  result_.fc = fc_.counters();
  result_.plant = node_.counters();
  result_.esc_timeouts = node_.escs().timeouts();
  result_.bus_frames = bus_.frames_sent();
  result_.rx_overflows = plant_port_->rx_overflows() + fc_port_->rx_overflows();
  result_.ticks = last + 1;
  result_.estimators = fc_.estimator().bank().snapshot_counters();
  for (const estimation::EstimatorCounters* c :
       {&result_.estimators.mass, &result_.estimators.dist_x, &result_.estimators.dist_y}) {
    result_.estimator_resets += c->resets_non_finite + c->resets_divergence + c->resets_mu_limit;
  }
  result_.baseline = fc_.estimator().baseline_counters();
  for (const estimation::BaselineChannelCounters* c :
       {&result_.baseline.mass, &result_.baseline.dist_x, &result_.baseline.dist_y}) {
    result_.estimator_resets += c->resets_non_finite;
  }
  return result_;
}

RunResult run_scenario(const Scenario& sc, RunObserver* observer, hal::BusObserver* bus_observer) {
  // On the heap: the flight task carries the estimators' training workspace (~300 KiB).
  const auto flight = std::make_unique<LockstepFlight>(sc);
  return flight->run(observer, bus_observer);
}

}  // namespace windhover::tools
