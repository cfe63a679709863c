#include "tools/common/scenario.hpp"

#include <cmath>

#include "hal/mem/sim_clock.hpp"

namespace windhover::tools {

PlantRig::PlantRig(const Scenario& sc) {
  sitl::PlantConfig pcfg;
  pcfg.vehicle = sc.vehicle;
  pcfg.payload = sc.payload;
  sitl::WindModel* air = &calm_;
  if (sc.wind != sitl::WindProfile::kNone) {
    sitl::WindParams wp;
    wp.profile = sc.wind;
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
  fcfg.estimators.seed = sc.seed;  // the networks' initial weights
  return fcfg;
}

std::uint64_t last_tick(const Scenario& sc) noexcept {
  return static_cast<std::uint64_t>(std::llround(sc.duration_s / control::kTs_s));
}

RunResult run_scenario(const Scenario& sc, RunObserver* observer, hal::BusObserver* bus_observer) {
  hal::SimClock clock;
  hal::MemoryBus bus(clock);
  bus.set_observer(bus_observer);
  hal::MemoryBus::Port* plant_port = bus.attach();
  hal::MemoryBus::Port* fc_port = bus.attach();

  PlantRig rig(sc);
  sitl::Plant& plant = rig.plant();
  sitl::PlantNode node(plant, *plant_port, /*publish_truth=*/true);

  app::FlightTask fc(flight_config(sc), *fc_port);

  const std::uint64_t period_us = static_cast<std::uint64_t>(std::llround(control::kTs_s * 1e6));
  const std::uint64_t last = last_tick(sc);
  MetricsAccumulator acc;
  RunResult res;
  for (std::uint64_t k = 0;; ++k) {
    clock.set_us(k * period_us);
    node.publish();
    TickRecord rec;
    rec.tick = k;
    rec.t_s = static_cast<double>(k) * control::kTs_s;
    rec.state = plant.state();
    rec.reference_m = trajectory::reference_m(sc.trajectory, rec.t_s);
    rec.truth = plant.truth();
    acc.add(rec.state.pos_m, rec.reference_m);
    if (k == last) {
      if (observer != nullptr) observer->on_tick(rec);
      break;
    }
    fc.step();
    rec.fc = &fc.telemetry();
    if (observer != nullptr) observer->on_tick(rec);
    node.receive();
    node.advance(clock.now_us());
  }
  res.metrics = acc.result();
  res.fc = fc.counters();
  res.plant = node.counters();
  res.esc_timeouts = node.escs().timeouts();
  res.bus_frames = bus.frames_sent();
  res.rx_overflows = plant_port->rx_overflows() + fc_port->rx_overflows();
  res.ticks = last + 1;
  res.estimators = fc.estimator().bank().snapshot_counters();
  for (const estimation::EstimatorCounters* c :
       {&res.estimators.mass, &res.estimators.dist_x, &res.estimators.dist_y}) {
    res.estimator_resets += c->resets_non_finite + c->resets_divergence + c->resets_mu_limit;
  }
  return res;
}

}  // namespace windhover::tools
