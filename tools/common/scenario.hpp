// One SITL flight in lockstep: the firmware's flight task and the plant node on an in-memory
// CAN bus with a simulated clock, in one process, deterministically.
//
// Per tick k (t_k = k Ts): the plant publishes the sensor frames of t_k; the metrics sample
// the true state against the reference at t_k; the flight task runs and sends its rotor
// command; the ESCs take it; the plant integrates [t_k, t_k+1]. Samples k = 0 .. duration/Ts.
#pragma once

#include <cstdint>
#include <string>

#include "firmware/app/flight_task.hpp"
#include "firmware/estimation/estimator_slot.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "hal/mem/memory_bus.hpp"
#include "sitl/plant.hpp"
#include "sitl/plant_node.hpp"
#include "tools/common/metrics.hpp"

namespace windhover::tools {

struct Scenario {
  trajectory::Kind trajectory = trajectory::Kind::kHelicalLemniscate;
  sitl::PayloadProfile payload = sitl::PayloadProfile::kStep;
  estimation::Mode estimator = estimation::Mode::kNominal;
  std::uint64_t seed = 1;   ///< drives the stochastic models (none are stochastic yet)
  double duration_s = 15.0;
  control::VehicleParams vehicle{};
};

/// Everything known about one tick, for logs.
struct TickRecord {
  std::uint64_t tick = 0;
  double t_s = 0.0;
  sitl::State state{};
  std::array<double, 3> reference_m{};
  sitl::PlantTruth truth{};
  const app::FlightTelemetry* fc = nullptr;  ///< null on the last sample (no control step)
};

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_tick(const TickRecord& record) = 0;
};

struct RunResult {
  Metrics metrics{};
  app::FlightCounters fc{};
  sitl::PlantNodeCounters plant{};
  std::uint64_t esc_timeouts = 0;
  std::uint64_t bus_frames = 0;
  std::uint64_t rx_overflows = 0;
  std::uint64_t ticks = 0;
};

/// Runs the scenario. observer gets every tick; bus_observer every frame on the bus.
RunResult run_scenario(const Scenario& scenario, RunObserver* observer = nullptr,
                       hal::BusObserver* bus_observer = nullptr);

}  // namespace windhover::tools
