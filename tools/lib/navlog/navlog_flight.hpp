// windhover-navlog's flight: one lockstep flight on real sensors with the onboard EKF held
// against the plant's truth at every tick, and shadow EKFs fed the same sensor frames off the
// bus, which do not fly the vehicle:
//   att30    started with an attitude error (Settings::att_error_deg, and told so);
//   outage   without GNSS for a window (the Fix2 transfers of the window dropped);
//   nodelay  fusing every sample on arrival, as if valid then (no delayed horizon);
//   delayed  the same frames, delay-compensated (nodelay's reference).
// NEES is taken on the horizon, where the covariance is: the error of the horizon's state
// against the truth at the horizon's time. What the program prints is navlog_report.hpp.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "sitl/sensors/rotation.hpp"
#include "tools/lib/runner/lockstep_flight.hpp"
#include "tools/lib/scenario/scenario.hpp"

namespace windhover::tools::navlog {

inline constexpr double kRadToDeg = 57.29577951308232;
inline constexpr double kGnssLatency_s = 0.12;  ///< the gnss profile's (docs/model.md "GNSS")

inline double norm3(const sitl::Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/// The shadows' settings (windhover-navlog's flags, tools/navlog/options.hpp).
struct Settings {
  double att_error_deg = 30.0;  ///< att30's initial attitude error [deg]
  double outage_from_s = 7.0;   ///< the outage's start [s]
  double gnss_sigma_h_m = -1.0, gnss_sigma_v_m = -1.0;  ///< the shadows' GNSS sigma (< 0: the flight's)
  double outage_s = 5.0;        ///< the outage's length [s]
  double nees_from_s = 1.0;     ///< NEES and RMS are taken from here on (after the initial transient)
};

/// One tick of a shadow EKF.
struct ShadowTick {
  double t_s;
  sitl::Vec3 pos_err, vel_err, att_err;  ///< output against the truth now
  sitl::Vec3 pos_err_less_bias;          ///< output against the truth plus the receiver's bias
  double pos_sigma_h;                    ///< the horizon's horizontal position sigma
  double nees_pos, nees_vel, nees_att;   ///< on the horizon
};

/// A shadow's ticks and its GNSS counters at the end of the flight.
struct ShadowTrack {
  std::string name;  ///< att30, outage, nodelay, delayed
  std::vector<ShadowTick> ticks;
  std::uint32_t gnss_rejected_gate = 0;
  std::uint32_t gnss_fused = 0;
};

/// What the flight measured.
struct Run {
  RunResult run;
  std::vector<double> nees_pos, nees_vel, nees_att;  ///< the onboard EKF's, each tick from nees_from_s
  double pos_rms_m = 0.0;                            ///< the onboard EKF's position RMS from nees_from_s
  sitl::Vec3 bg_true{}, ba_true{}, bg_est{}, ba_est{}, bg_sd{}, ba_sd{};  ///< IMU biases at the end
  std::vector<ShadowTrack> shadows;                  ///< att30, then (GNSS) outage, nodelay, delayed
};

/// Flies scenario (its sensors mocap or gnss) with the shadows; csv (may be null) gets one row
/// per tick (truth, estimate, the horizon's covariance and NEES, the GNSS fixes, the innovations).
Run fly(const Scenario& scenario, const Settings& settings, std::FILE* csv);

}  // namespace windhover::tools::navlog
