// The faults of the plant's sensor models (--fault gnss-outage, imu-bias-jump, gyro-stuck,
// baro-step, mag-interference; sitl/fault_spec.hpp, docs/faults.md "Faults of the sensors"):
// physically the sensor's, so they are injected where the sensor produces its output, not on
// the CAN link, and what reaches the bus is a well-formed message with a wrong (or no) value.
//
// Times: a fault is active over [START, END) of flight time, evaluated
//   IMU            at the start of each integrator step (1 kHz): the bias jump is added to the
//                  step's measured rate or specific force; a stuck gyro axis keeps the rate of
//                  the step before the fault began (its last value) for the whole window;
//   GNSS           at the tick the fix would be sent: no Fix2 goes out (the receiver's errors
//                  run on, as in a scenario's outage windows, whose times are of validity);
//   baro, mag      at the sample's tick (both have no latency by default): the altitude steps by
//                  METRES (the pressure is that altitude's through the ISA troposphere); GAUSS is
//                  added to the field along the magnetometer's body X axis (a body-fixed source,
//                  e.g. a current loop on the airframe).
// Several active faults of one kind add up (gyro-stuck: any one holds its axis). No random draw
// depends on a fault, so a faulty flight's noise is the fault-free flight's, sample for sample.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sitl/fault_spec.hpp"

namespace windhover::sitl {

/// A flight's sensor model faults, fixed size (the plant's configuration).
struct SensorFaults {
  std::array<FaultSpec, kMaxSensorFaults> specs{};
  std::size_t count = 0;
};

/// The sensor model faults among specs, in order (beyond kMaxSensorFaults they are dropped:
/// sensor_fault_refusal refuses such a list first).
SensorFaults sensor_faults_of(const std::vector<FaultSpec>& specs);

/// What the faults active at one instant do to the IMU.
struct ImuFaultState {
  bool any = false;
  std::array<double, 3> gyro_offset_radps{};
  std::array<double, 3> accel_offset_mps2{};
  std::array<bool, 3> gyro_stuck{};
};
[[nodiscard]] ImuFaultState imu_faults_at(const SensorFaults& f, double t_s) noexcept;
[[nodiscard]] bool gnss_outage_at(const SensorFaults& f, double t_s) noexcept;
/// true when a baro-step is active at t_s; metres: their sum.
[[nodiscard]] bool baro_step_at(const SensorFaults& f, double t_s, double& metres) noexcept;
/// true when a mag-interference is active at t_s; gauss: their sum (body X).
[[nodiscard]] bool mag_interference_at(const SensorFaults& f, double t_s, double& gauss) noexcept;

/// What the faults did (SensorSuite::fault_counters()).
struct SensorFaultCounters {
  std::uint64_t imu_steps = 0;       ///< integrator steps with an IMU fault
  std::uint64_t fixes_withheld = 0;  ///< GNSS fixes not sent
  std::uint64_t baro_samples = 0;    ///< barometer samples stepped
  std::uint64_t mag_samples = 0;     ///< magnetometer samples with the interference
};

}  // namespace windhover::sitl
