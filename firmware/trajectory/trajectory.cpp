#include "firmware/trajectory/trajectory.hpp"

#include <cmath>

#include "firmware/math/elementary.hpp"

namespace windhover::trajectory {

namespace {

std::array<double, 3> lemniscate(double w_radps, double t_s, double z_m) noexcept {
  const double s = math::sin(w_radps * t_s);
  const double c = math::cos(w_radps * t_s);
  const double den = 1.0 + s * s;
  return {c / den, c * s / den, z_m};
}

std::array<double, 3> waypoint_reference(const Path& p, double t) noexcept {
  const std::size_t n = p.waypoint_count < kMaxWaypoints ? p.waypoint_count : kMaxWaypoints;
  if (n == 0) return {0.0, 0.0, kZ0_m};
  if (n == 1 || !(t > p.waypoints[0].t_s)) return p.waypoints[0].pos_m;
  if (t >= p.waypoints[n - 1].t_s) return p.waypoints[n - 1].pos_m;
  std::size_t i = 0;  // segment [i, i + 1] holds t
  while (i + 2 < n && t >= p.waypoints[i + 1].t_s) ++i;
  const Waypoint& a = p.waypoints[i];
  const Waypoint& b = p.waypoints[i + 1];
  const double h = b.t_s - a.t_s;
  if (!(h > 0.0)) return b.pos_m;
  const double s = (t - a.t_s) / h;
  std::array<double, 3> out{};
  if (p.interpolation == Interpolation::kLinear) {
    for (std::size_t k = 0; k < 3; ++k) out[k] = a.pos_m[k] + s * (b.pos_m[k] - a.pos_m[k]);
    return out;
  }
  // Catmull-Rom tangents for uneven spacing: the chord from the previous to the next waypoint
  // over its time; zero at both ends so the vehicle starts and stops at rest.
  const double h00 = (2.0 * s - 3.0) * s * s + 1.0;
  const double h10 = ((s - 2.0) * s + 1.0) * s;
  const double h01 = (3.0 - 2.0 * s) * s * s;
  const double h11 = (s - 1.0) * s * s;
  for (std::size_t k = 0; k < 3; ++k) {
    double ma = 0.0;
    double mb = 0.0;
    if (i > 0) {
      const Waypoint& prev = p.waypoints[i - 1];
      ma = (b.pos_m[k] - prev.pos_m[k]) / (b.t_s - prev.t_s);
    }
    if (i + 2 < n) {
      const Waypoint& next = p.waypoints[i + 2];
      mb = (next.pos_m[k] - a.pos_m[k]) / (next.t_s - a.t_s);
    }
    out[k] = h00 * a.pos_m[k] + h10 * h * ma + h01 * b.pos_m[k] + h11 * h * mb;
  }
  return out;
}

double poly(const std::array<double, kPolyCoefficients>& c, double tau) noexcept {
  double v = 0.0;
  for (std::size_t i = kPolyCoefficients; i-- > 0;) v = v * tau + c[i];  // Horner
  return v;
}

std::array<double, 3> polynomial_reference(const Path& p, double t) noexcept {
  const std::size_t n = p.segment_count < kMaxSegments ? p.segment_count : kMaxSegments;
  if (n == 0) return {0.0, 0.0, kZ0_m};
  double start = 0.0;
  std::size_t i = 0;
  double tau = t < 0.0 ? 0.0 : t;
  for (; i + 1 < n; ++i) {
    if (tau < start + p.segments[i].duration_s) break;
    start += p.segments[i].duration_s;
  }
  tau -= start;
  if (tau > p.segments[i].duration_s) tau = p.segments[i].duration_s;  // hold the end
  return {poly(p.segments[i].coeff[0], tau), poly(p.segments[i].coeff[1], tau),
          poly(p.segments[i].coeff[2], tau)};
}

}  // namespace

std::array<double, 3> reference_m(const Path& path, double t) noexcept {
  if (path.kind == Kind::kWaypoints) return waypoint_reference(path, t);
  if (path.kind == Kind::kPolynomial) return polynomial_reference(path, t);
  return reference_m(path.kind, t);
}

std::array<double, 3> reference_m(Kind kind, double t) noexcept {
  switch (kind) {
    case Kind::kLinear:  // (25)
      return {0.2 * t + 1.0, 0.2 * t + 1.0, 5.0 + kZ0_m};
    case Kind::kCircular:  // (26)
      return {math::cos(0.4 * t) + 1.0, math::sin(0.4 * t) + 1.0, 5.0 + kZ0_m};
    case Kind::kHelical:  // (27)
      return {math::cos(0.8 * t), math::sin(0.8 * t), 0.4 * t + kZ0_m};
    case Kind::kCyclicHelical:  // (28)
      return {math::cos(1.6 * t), math::sin(1.6 * t), math::sin(0.4 * t) + kZ0_m};
    case Kind::kLemniscate:  // (29)
      return lemniscate(0.4, t, kZ0_m);
    case Kind::kHelicalLemniscate:  // (30)
      return lemniscate(0.8, t, 0.1 * t + kZ0_m);
    case Kind::kWaypoints:
    case Kind::kPolynomial:
      break;
  }
  return {0.0, 0.0, kZ0_m};
}

std::string_view name(Kind kind) noexcept {
  switch (kind) {
    case Kind::kLinear: return "linear";
    case Kind::kCircular: return "circular";
    case Kind::kHelical: return "helical";
    case Kind::kCyclicHelical: return "cyclic-helical";
    case Kind::kLemniscate: return "lemniscate";
    case Kind::kHelicalLemniscate: return "helical-lemniscate";
    case Kind::kWaypoints: return "waypoints";
    case Kind::kPolynomial: return "polynomial";
  }
  return "unknown";
}

std::optional<Kind> from_name(std::string_view n) noexcept {
  for (Kind k : kAllKinds) {
    if (name(k) == n) return k;
  }
  return std::nullopt;
}

}  // namespace windhover::trajectory
