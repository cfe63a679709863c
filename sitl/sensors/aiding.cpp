#include "sitl/sensors/aiding.hpp"

#include <cmath>

namespace windhover::sitl {

namespace {
std::array<GaussMarkov, 3> gnss_bias(const GnssParams& p, double dt, GaussianNoise& rng) noexcept {
  GaussMarkov bx(p.pos_bias_h_m, p.bias_correlation_s, dt, rng);
  GaussMarkov by(p.pos_bias_h_m, p.bias_correlation_s, dt, rng);
  GaussMarkov bz(p.pos_bias_v_m, p.bias_correlation_s, dt, rng);
  return {bx, by, bz};
}
}  // namespace

GnssModel::GnssModel(const GnssParams& p, std::uint64_t seed, double interval_s) noexcept
    : p_(p), rng_(seed), bias_(gnss_bias(p, interval_s, rng_)) {}

bool GnssModel::in_outage(double t) const noexcept {
  for (std::size_t i = 0; i < p_.outage_count && i < GnssParams::kMaxOutages; ++i) {
    if (t >= p_.outages[i][0] && t < p_.outages[i][1]) return true;
  }
  return false;
}

GnssSample GnssModel::measure(const State& x, double t_valid_s) noexcept {
  GnssSample s;
  s.fresh = true;
  s.t_valid_s = t_valid_s;
  const double pos_sigma[3] = {p_.pos_noise_h_m, p_.pos_noise_h_m, p_.pos_noise_v_m};
  const double vel_sigma[3] = {p_.vel_noise_h_mps, p_.vel_noise_h_mps, p_.vel_noise_v_mps};
  for (std::size_t i = 0; i < 3; ++i) {
    s.pos_m[i] = x.pos_m[i] + bias_[i].value() + pos_sigma[i] * rng_.next();
    s.vel_mps[i] = x.vel_mps[i] + vel_sigma[i] * rng_.next();
    bias_[i].step(rng_);
  }
  return s;
}

Vec3 GnssModel::bias_m() const noexcept { return {bias_[0].value(), bias_[1].value(), bias_[2].value()}; }

MocapModel::MocapModel(const MocapParams& p, std::uint64_t seed) noexcept : p_(p), rng_(seed) {}

MocapSample MocapModel::measure(const State& x, double t_valid_s) noexcept {
  MocapSample s;
  s.fresh = true;
  s.t_valid_s = t_valid_s;
  Vec3 n{};
  for (std::size_t i = 0; i < 3; ++i) s.pos_m[i] = x.pos_m[i] + p_.pos_noise_m * rng_.next();
  for (std::size_t i = 0; i < 3; ++i) n[i] = p_.att_noise_rad * rng_.next();
  s.quat_wxyz = quat_of_dcm(mul(attitude_dcm(x.att_rad), exp_so3(n)));
  return s;
}

double isa_pressure_pa(double p0, double t0, double h) noexcept {
  constexpr double kLapse_Kpm = 0.0065;
  constexpr double kExponent = 5.25588;  // g M / (R* L) of the ISA troposphere
  return p0 * std::pow(1.0 - kLapse_Kpm * h / t0, kExponent);
}

BaroModel::BaroModel(const BaroParams& p, std::uint64_t seed, double interval_s) noexcept
    : p_(p), rng_(seed), drift_(p.drift_m, p.drift_correlation_s, interval_s, rng_) {}

BaroSample BaroModel::measure(const State& x, double t_valid_s) noexcept {
  BaroSample s;
  s.fresh = true;
  s.t_valid_s = t_valid_s;
  s.altitude_m = x.pos_m[2] + drift_.value() + p_.noise_m * rng_.next();
  s.pressure_pa = isa_pressure_pa(p_.ground_pressure_pa, p_.temperature_k, s.altitude_m);
  s.temperature_k = p_.temperature_k - 0.0065 * x.pos_m[2];
  drift_.step(rng_);
  return s;
}

MagModel::MagModel(const MagParams& p, std::uint64_t seed, double interval_s) noexcept
    : p_(p), rng_(seed), sigma_gauss_(white_sigma(p.noise_density_gauss_rthz, interval_s)) {
  const double inc = p.inclination_deg * kDegToRad;
  const double dec = p.declination_deg * kDegToRad;
  earth_ = {p.field_gauss * std::cos(inc) * std::sin(dec), p.field_gauss * std::cos(inc) * std::cos(dec),
            -p.field_gauss * std::sin(inc)};
}

MagSample MagModel::measure(const State& x, double t_valid_s) noexcept {
  MagSample s;
  s.fresh = true;
  s.t_valid_s = t_valid_s;
  const Vec3 b = mul(transpose(attitude_dcm(x.att_rad)), earth_);
  for (std::size_t i = 0; i < 3; ++i) s.field_gauss[i] = b[i] + p_.offset_gauss[i] + sigma_gauss_ * rng_.next();
  return s;
}

}  // namespace windhover::sitl
