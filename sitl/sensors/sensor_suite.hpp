// The plant's sensors as one object the plant owns: the IMU sampled inside the integrator, the
// aiding sensors sampled on their own rates from a history of the true state (for their
// latencies), and the output of each control period (sensor_output.hpp) for the node that
// publishes it. Fixed sizes, no allocation. A suite with no sensor enabled (the ideal profile)
// does nothing at all, so the plant's flights stay bit-identical to those without it.
//
// Timing. Period k integrates [k Ts, (k+1) Ts]; its output has tick k+1. A sensor of rate f
// samples at the ticks that are multiples of 1 / (f Ts); a sample taken at tick n with latency
// L describes the state at tick n - L / Ts (its time of validity) and arrives in the output of
// tick n. No sample is produced before its time of validity reaches 0.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "sitl/rigid_body.hpp"
#include "sitl/sensors/aiding.hpp"
#include "sitl/sensors/imu.hpp"
#include "sitl/sensors/sensor_faults.hpp"
#include "sitl/sensors/sensor_output.hpp"
#include "sitl/sensors/sensor_params.hpp"

namespace windhover::sitl {

class SensorSuite {
 public:
  static constexpr std::size_t kHistory = kSensorHistoryPeriods;  ///< true states kept, one per period
  static constexpr std::size_t kImuQueue = kImuQueuePeriods;      ///< IMU deltas in flight

  /// Rates and latencies must be whole periods (check_sensor_params); the initial state is the
  /// truth at tick 0; faults: injected in the sensors' output (sensor_faults.hpp).
  SensorSuite(const SensorSuiteParams& params, double period_s, unsigned substeps,
              const State& initial, const SensorFaults& faults = {}) noexcept;

  [[nodiscard]] bool active() const noexcept { return active_; }
  void begin_period() noexcept;
  /// One integrator step inside the period.
  void on_step(const State& x0, const State& x1) noexcept;
  /// The period ended at tick (t = tick Ts) with state x.
  void end_period(std::uint64_t tick, const State& x) noexcept;

  [[nodiscard]] const SensorOutput& output() const noexcept { return out_; }
  [[nodiscard]] const SensorSuiteParams& params() const noexcept { return p_; }
  [[nodiscard]] const ImuModel& imu() const noexcept { return imu_; }
  [[nodiscard]] const GnssModel& gnss() const noexcept { return gnss_; }
  [[nodiscard]] const BaroModel& baro() const noexcept { return baro_; }
  [[nodiscard]] const MagModel& mag() const noexcept { return mag_; }
  [[nodiscard]] const SensorFaultCounters& fault_counters() const noexcept { return fault_cnt_; }

 private:
  struct Schedule {
    bool enabled = false;
    std::uint32_t every = 1;    ///< ticks between samples
    std::uint32_t latency = 0;  ///< ticks
  };
  void sample_aiding(std::uint64_t tick) noexcept;
  [[nodiscard]] static bool due(const Schedule& s, std::uint64_t tick) noexcept;

  SensorSuiteParams p_;
  double period_s_;
  double step_s_;
  SensorFaults faults_;
  std::uint64_t period_start_tick_ = 0;  ///< the tick the current period started at
  unsigned step_in_period_ = 0;
  SensorFaultCounters fault_cnt_{};
  bool active_;
  Schedule imu_s_, gnss_s_, mocap_s_, baro_s_, mag_s_;
  ImuModel imu_;
  GnssModel gnss_;
  MocapModel mocap_;
  BaroModel baro_;
  MagModel mag_;
  std::array<State, kHistory> history_{};
  std::array<ImuSample, kImuQueue> imu_queue_{};
  SensorOutput out_{};
};

}  // namespace windhover::sitl
