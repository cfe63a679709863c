// The aiding sensors: GNSS, motion capture, barometer, magnetometer. Each measures the true
// state at its sample's time of validity (the suite hands it the state from its history) and
// advances its own slow errors by one sample interval per sample.
//
//   GNSS   p~ = p + b + n_p,  v~ = v + n_v;  b Gauss-Markov per axis (sigma, tau)
//   mocap  p~ = p + n_p,      R~ = R exp(n_R)
//   baro   h~ = Z + d + n_h,  d Gauss-Markov;  p~ = P0 (1 - L h~ / T0)^(g M / (R* L)) (ISA)
//   mag    m~ = R^T m_e + o + n_m,  m_e = F (cos I sin D, cos I cos D, -sin I)  (X east, Y north, Z up)
#pragma once

#include <array>
#include <cstdint>

#include "sitl/rigid_body.hpp"
#include "sitl/sensors/noise_process.hpp"
#include "sitl/sensors/rotation.hpp"
#include "sitl/sensors/sensor_output.hpp"
#include "sitl/sensors/sensor_params.hpp"

namespace windhover::sitl {

class GnssModel {
 public:
  GnssModel(const GnssParams& params, std::uint64_t seed, double interval_s) noexcept;
  GnssSample measure(const State& x, double t_valid_s) noexcept;
  [[nodiscard]] Vec3 bias_m() const noexcept;
  /// Whether t lies in one of the outage windows.
  [[nodiscard]] bool in_outage(double t_s) const noexcept;

 private:
  GnssParams p_;
  GaussianNoise rng_;
  std::array<GaussMarkov, 3> bias_;
};

class MocapModel {
 public:
  MocapModel(const MocapParams& params, std::uint64_t seed) noexcept;
  MocapSample measure(const State& x, double t_valid_s) noexcept;

 private:
  MocapParams p_;
  GaussianNoise rng_;
};

class BaroModel {
 public:
  BaroModel(const BaroParams& params, std::uint64_t seed, double interval_s) noexcept;
  BaroSample measure(const State& x, double t_valid_s) noexcept;
  [[nodiscard]] double drift_m() const noexcept { return drift_.value(); }

 private:
  BaroParams p_;
  GaussianNoise rng_;
  GaussMarkov drift_;
};

class MagModel {
 public:
  MagModel(const MagParams& params, std::uint64_t seed, double interval_s) noexcept;
  MagSample measure(const State& x, double t_valid_s) noexcept;
  /// The earth field m_e in the world frame [gauss].
  [[nodiscard]] const Vec3& earth_field_gauss() const noexcept { return earth_; }

 private:
  MagParams p_;
  GaussianNoise rng_;
  double sigma_gauss_;
  Vec3 earth_;
};

/// ISA troposphere: static pressure at altitude h above the reference [Pa].
double isa_pressure_pa(double ground_pressure_pa, double ground_temperature_k, double altitude_m) noexcept;

}  // namespace windhover::sitl
