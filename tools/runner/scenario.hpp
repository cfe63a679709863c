// One SITL flight in lockstep: the firmware's flight task and the plant node on an in-memory
// CAN bus with a simulated clock, in one process, deterministically.
//
// Per tick k (t_k = k Ts): the plant publishes the sensor frames of t_k; the metrics sample
// the true state against the reference at t_k; the flight task runs and sends its rotor
// command; the ESCs take it; the plant integrates [t_k, t_k+1]. Samples k = 0 .. duration/Ts.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "firmware/app/flight_task.hpp"
#include "firmware/estimation/estimator_slot.hpp"
#include "firmware/trajectory/trajectory.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/plant.hpp"
#include "sitl/plant_node.hpp"
#include "sitl/wind_profile.hpp"
#include "tools/runner/metrics.hpp"

namespace windhover::tools {

/// Estimator settings a scenario may override; unset ones follow the believed vehicle (mass
/// bounds 0.5 m .. 4 m, rate limit m per tick) or the bank's defaults.
struct EstimatorSettings {
  std::optional<double> mass_min_kg, mass_max_kg, mass_step_kg;
  std::optional<double> dist_max_mps2, dist_step_mps2;
  std::optional<int> collect_ticks, batch_units_per_tick;
};

struct Scenario {
  trajectory::Path trajectory = trajectory::Kind::kHelicalLemniscate;
  sitl::PayloadParams payload = sitl::PayloadProfile::kStep;
  sitl::WindParams wind = sitl::WindProfile::kNone;  ///< its seed is ignored: Scenario::seed
  estimation::Mode estimator = estimation::Mode::kNominal;
  std::uint64_t seed = 1;   ///< the wind noise and the neural networks' initial weights
  double duration_s = 15.0;
  control::VehicleParams vehicle{};
  control::CascadeGains gains{};         ///< Table 2
  EstimatorSettings estimator_settings{};
  sitl::SensorNoise sensor_noise{};      ///< its seed is ignored: derived from Scenario::seed
};

/// The plant side of a scenario: the wind model and the plant that owns the dynamics. The
/// in-process runner and the plant process (windhover-plant) build it the same way, so both
/// fly the same physics for the same flags.
class PlantRig {
 public:
  explicit PlantRig(const Scenario& scenario);
  [[nodiscard]] sitl::Plant& plant() noexcept { return *plant_; }
  /// The paper's wind model, or null when the scenario has no wind.
  [[nodiscard]] const sitl::PaperWind* wind() const noexcept { return paper_wind_.get(); }

 private:
  std::unique_ptr<sitl::PaperWind> paper_wind_;
  sitl::CalmAir calm_;
  std::unique_ptr<sitl::Plant> plant_;
};

/// The flight task's configuration for a scenario (the firmware side; windhover-fc uses it too).
app::FlightConfig flight_config(const Scenario& scenario);

/// Number of the last sample: samples k = 0 .. last_tick(scenario), t_k = k Ts.
std::uint64_t last_tick(const Scenario& scenario) noexcept;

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
  estimation::BankCounters estimators{};  ///< the neural estimators (neuro mode)
  estimation::BaselineCounters baseline{};  ///< the classic baselines (dob, rls mode)
  std::uint64_t estimator_resets = 0;     ///< networks (or baseline states) reset by the protection layer
};

/// One lockstep flight whose flight task can be reached before the run (e.g. to load
/// estimator weights: windhover-sim --weights) and after it (--save-weights). run_scenario is
/// this class flown once.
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

/// Runs the scenario. observer gets every tick; bus_observer every frame on the bus.
RunResult run_scenario(const Scenario& scenario, RunObserver* observer = nullptr,
                       hal::BusObserver* bus_observer = nullptr);

}  // namespace windhover::tools
