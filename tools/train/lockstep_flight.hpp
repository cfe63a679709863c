// A lockstep SITL flight whose flight task can be reached before and after the run: what
// `windhover-sim --weights` (load pre-trained networks before the first tick) and
// `--save-weights` (read them after the last) need.
//
// tools::run_scenario builds its FlightTask inside the call and offers no hook to it, so this
// class performs the same tick sequence with the same parts (PlantRig, flight_config,
// last_tick, MetricsAccumulator). tests/tools/test_lockstep_flight.cpp checks that a flight
// without hooks is bit-identical to run_scenario (metrics, counters, the CSV log), so the two
// cannot drift apart silently. If run_scenario gains a hook, this class should go.
#pragma once

#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "tools/common/scenario.hpp"

namespace windhover::tools {

class LockstepFlight {
 public:
  explicit LockstepFlight(const Scenario& scenario);
  LockstepFlight(const LockstepFlight&) = delete;
  LockstepFlight& operator=(const LockstepFlight&) = delete;

  /// The flight task: configure it (e.g. load estimator weights) before run(), read it after.
  [[nodiscard]] app::FlightTask& task() noexcept { return fc_; }
  [[nodiscard]] const app::FlightTask& task() const noexcept { return fc_; }

  /// Flies the scenario once, as run_scenario does. A second call is refused (ran() is true
  /// and the result of the first run is returned): the plant and the task have moved on.
  RunResult run(RunObserver* observer = nullptr, hal::BusObserver* bus_observer = nullptr);
  [[nodiscard]] bool ran() const noexcept { return ran_; }

 private:
  Scenario sc_;
  hal::SimClock clock_;
  hal::MemoryBus bus_;
  hal::MemoryBus::Port* plant_port_;
  hal::MemoryBus::Port* fc_port_;
  PlantRig rig_;
  sitl::PlantNode node_;
  app::FlightTask fc_;
  bool ran_ = false;
  RunResult result_{};
};

}  // namespace windhover::tools
