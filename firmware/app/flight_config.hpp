// The flight task's configuration: vehicle, gains, trajectory, estimator, failsafe limits.
// Light (no estimator, no Eigen): tools, the image's command line and tests that only configure
// a flight include this, not flight_task.hpp.
#pragma once

#include <cstdint>

#include "firmware/app/nav_config.hpp"
#include "firmware/control/pid.hpp"
#include "firmware/control/vehicle.hpp"
#include "firmware/estimation/bank_config.hpp"
#include "firmware/estimation/mode.hpp"
#include "firmware/math/real.hpp"
#include "firmware/safety/failsafe.hpp"
#include "firmware/trajectory/trajectory.hpp"

namespace windhover::app {

struct FlightConfig {
  control::VehicleParams vehicle{};
  control::CascadeGains gains{};
  trajectory::Path trajectory = trajectory::Kind::kHelicalLemniscate;
  estimation::Mode estimator = estimation::Mode::kNominal;
  estimation::BankConfig estimators{};  ///< the neural estimators (neuro mode) and their bootstrap
  Real yaw_ref_rad = 0.0;          ///< the paper flies with yaw 0
  std::uint8_t node_id = 10;         ///< DroneCAN node ID of the flight controller
  std::uint8_t esc_priority = 8;     ///< RawCommand priority (0 = highest)
  std::uint8_t status_priority = 24; ///< NodeStatus priority
  std::uint32_t status_every_ticks = 100;  ///< NodeStatus period: 1 s
  /// Bumpless hand-over of the Z integrator when the mass estimate's source changes (nominal
  /// value <-> trained network, or the failsafe's nominal values); true (the default) since
  /// issue 23, false flies the paper's law as printed (docs/model.md, "Hand-over of the Z
  /// integrator").
  bool mass_handover = true;
  safety::FailsafeLimits failsafe{};
  std::uint32_t failsafe_status_every_ticks = 10;  ///< 0x120 period while engaged: 100 ms
  Real hold_descent_mps = 1.0;      ///< hold: controlled descent speed [m/s]
  Real hold_velocity_gain_ps = 2.0; ///< hold: velocity loop gain [1/s]
  Real hold_velocity_integral_ps2 = 1.0;  ///< hold: vertical speed integral gain [1/s^2]
  NavConfig nav{};  ///< real sensors through the onboard EKF (sensor profiles other than ideal)
};

}  // namespace windhover::app
