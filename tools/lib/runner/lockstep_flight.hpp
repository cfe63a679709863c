// One SITL flight in lockstep: the firmware's flight task and the plant node on an in-memory
// CAN bus with a simulated clock, in one process, deterministically.
//
// Per tick k (t_k = k Ts): the plant publishes the sensor frames of t_k; the metrics sample
// the true state against the reference at t_k; the flight task runs and sends its rotor
// command; the ESCs take it; the plant integrates [t_k, t_k+1]. Samples k = 0 .. duration/Ts.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "firmware/app/flight_telemetry.hpp"
#include "firmware/estimation/baseline_common.hpp"
#include "firmware/estimation/estimator_counters.hpp"
#include "firmware/safety/failsafe.hpp"
#include "firmware/safety/tick_guard.hpp"
#include "hal/mem/memory_bus.hpp"
#include "hal/mem/sim_clock.hpp"
#include "sitl/fault_injector.hpp"
#include "sitl/plant.hpp"
#include "sitl/plant_node.hpp"
#include "tools/lib/runner/metrics.hpp"
#include "tools/lib/runner/plant_rig.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::app {
class FlightTask;
}  // namespace windhover::app

namespace windhover::tools {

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

/// Every frame the flight task sent, checked: RawCommands must decode and stay within the
/// ESC's range (|cmd| <= 8191, >= 0 for forward-only ESCs), status frames must decode.
struct CommandAudit {
  std::uint64_t commands = 0;
  std::uint64_t out_of_range = 0;   ///< commands outside the range, or undecodable frames
  std::uint64_t status_frames = 0;
  std::uint64_t non_finite_outputs = 0;  ///< control outputs the firmware replaced (never sent)
};

/// The onboard EKF against the plant's truth, every tick it flew on real sensors (from the
/// EKF's initialisation on; FlightConfig::nav).
struct NavMetrics {
  bool enabled = false;
  std::uint64_t samples = 0;
  double pos_rms_m = 0.0, vel_rms_mps = 0.0, att_rms_deg = 0.0;
  double pos_max_m = 0.0, att_max_deg = 0.0;
  std::uint32_t health_flags = 0;  ///< nav::HealthFlag bits at the end
  std::uint32_t health_flags_seen = 0;  ///< every bit raised on any tick of the flight
  bool flagged = false;                 ///< a health flag was raised on some tick ...
  std::uint64_t first_flag_tick = 0;    ///< ... first on this one
  std::uint32_t degraded_ticks = 0;     ///< ticks flown on a degraded estimate (app::NavInput)
  // The flight task's input counters (app::NavInputCounters) and the EKF's per sensor
  // (nav::SensorCounters, in nav::Sensor order: gnss, mocap, baro, mag), copied so this header
  // stays free of the EKF's.
  std::uint32_t unhealthy_ticks = 0, imu_intervals = 0, refused_imu = 0, held_imu = 0,
                bad_messages = 0, dropped_samples = 0;
  struct SensorCounts {
    std::uint32_t received = 0, fused = 0, rejected_gate = 0, rejected_late = 0, rejected_input = 0,
                  resets = 0;
  };
  std::array<SensorCounts, 4> sensors{};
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
  safety::Failsafe failsafe{};            ///< the flight task's failsafe at the end
  safety::GuardCounters guard{};          ///< fresh / late / predicted ticks
  sitl::FaultCounters faults{};
  CommandAudit audit{};                   ///< what the flight task put on the bus
  sitl::GroundContact ground{};           ///< the plant's contact with the ground
  NavMetrics nav{};                       ///< the EKF's errors (real sensors only)
};

/// The flight task's port, audited: every frame it sends is checked before anything (faults,
/// bus) can touch it.
class CommandAuditor final : public hal::CanPort {
 public:
  CommandAuditor(hal::CanPort& inner, bool reversible) noexcept : inner_(inner), reversible_(reversible) {}
  hal::SendStatus send(const hal::CanFrame& frame) noexcept override;
  bool receive(hal::ReceivedFrame& out) noexcept override { return inner_.receive(out); }
  [[nodiscard]] const CommandAudit& audit() const noexcept { return audit_; }

 private:
  void check(const hal::CanFrame& frame) noexcept;
  hal::CanPort& inner_;
  bool reversible_;
  CommandAudit audit_{};
};

/// One lockstep flight whose flight task can be reached before the run (e.g. to load
/// estimator weights: windhover-sim --weights) and after it (--save-weights). run_scenario is
/// this class flown once.
class LockstepFlight {
 public:
  explicit LockstepFlight(const Scenario& scenario);
  LockstepFlight(const LockstepFlight&) = delete;
  LockstepFlight& operator=(const LockstepFlight&) = delete;
  ~LockstepFlight();

  /// The flight task: configure it (e.g. load estimator weights) before run(), read it after.
  [[nodiscard]] app::FlightTask& task() noexcept { return *fc_; }
  [[nodiscard]] const app::FlightTask& task() const noexcept { return *fc_; }
  /// The plant (its sensor models' biases, for the estimator's consistency checks).
  [[nodiscard]] const sitl::Plant& plant() noexcept { return rig_.plant(); }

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
  sitl::FaultInjector injector_;
  sitl::FaultyPort fc_link_;  ///< the flight task's side of the bus, through the faults
  CommandAuditor auditor_;
  PlantRig rig_;
  sitl::PlantNode node_;
  /// On the heap, so that this header does not need the task's (and the estimators', Eigen's)
  /// headers; a program that reaches into the task includes firmware/app/flight_task.hpp.
  std::unique_ptr<app::FlightTask> fc_;
  bool ran_ = false;
  RunResult result_{};
};

/// Runs the scenario. observer gets every tick; bus_observer every frame on the bus.
RunResult run_scenario(const Scenario& scenario, RunObserver* observer = nullptr,
                       hal::BusObserver* bus_observer = nullptr);

}  // namespace windhover::tools
