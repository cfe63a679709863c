// What the flight task needs to fly on real sensors through the onboard EKF (nav_input.hpp):
// whether it does, the initial estimate, and the facts of the site a real vehicle would be
// configured with (the earth's field there, the GNSS tangent plane's origin, the barometer's
// reference atmosphere). Light: no Eigen, no EKF.
#pragma once

#include <array>

#include "firmware/can/geodetic.hpp"
#include "firmware/math/real.hpp"

namespace windhover::app {

struct NavConfig {
  /// false (the ideal profile): the task flies on the snapshot frames, as the paper's tables.
  /// true: it reassembles the sensor messages, runs nav::Ekf and flies on its estimate.
  bool enabled = false;
  /// The initial estimate: where the vehicle is armed, at rest, in the plant's angles
  /// (phi, theta, psi; docs/model.md "Frames"), with its 1-sigma uncertainties.
  std::array<Real, 3> init_pos_m{Real(0), Real(0), Real(20)};
  std::array<Real, 3> init_att_rad{};
  Real init_pos_sigma_m = Real(0.5);
  Real init_vel_sigma_mps = Real(0.5);
  Real init_att_sigma_rad = Real(0.05);
  /// The earth's magnetic field at the site, world frame (X east, Y north, Z up) [gauss]: 0.5 G,
  /// inclination 60 deg, declination 2 deg (the plant's default, docs/model.md "Magnetometer").
  std::array<Real, 3> earth_field_gauss{Real(0.0087248741756252), Real(0.24984770675477395),
                                        Real(-0.4330127018922193)};
  can::GeodeticOrigin origin{};          ///< Fix2's tangent plane (firmware/can/geodetic.hpp)
  Real baro_reference_pa = Real(101325); ///< ISA pressure at Z = 0
  Real baro_reference_k = Real(288.15);  ///< ISA temperature at Z = 0
  /// Delayed horizon of the EKF [periods]: at least the largest latency (GNSS 120 ms: 12).
  int horizon_periods = 12;
  /// false: every sample fused on arrival as if valid then (no horizon; the comparison of
  /// docs/estimator.md, "On the plant's sensors").
  bool delay_compensation = true;
  /// The GNSS errors the EKF assumes per fix (1 sigma), as a receiver's data sheet would give
  /// them (the plant's receiver, docs/model.md "GNSS"). Position: the white noise and the slowly
  /// varying bias together, sqrt(0.3^2 + 0.5^2) and sqrt(0.5^2 + 0.8^2) m, since the EKF has no
  /// bias state (docs/estimator.md, "GNSS bias"); velocity: 0.1 m/s horizontal, 0.15 vertical.
  Real gnss_pos_h_m = Real(0.5831);
  Real gnss_pos_v_m = Real(0.9434);
  Real gnss_vel_h_mps = Real(0.1);
  Real gnss_vel_v_mps = Real(0.15);
};

}  // namespace windhover::app
