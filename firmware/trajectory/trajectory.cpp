#include "firmware/trajectory/trajectory.hpp"

#include <cmath>

namespace windhover::trajectory {

namespace {

std::array<double, 3> lemniscate(double w_radps, double t_s, double z_m) noexcept {
  const double s = std::sin(w_radps * t_s);
  const double c = std::cos(w_radps * t_s);
  const double den = 1.0 + s * s;
  return {c / den, c * s / den, z_m};
}

}  // namespace

std::array<double, 3> reference_m(Kind kind, double t) noexcept {
  switch (kind) {
    case Kind::kLinear:  // (25)
      return {0.2 * t + 1.0, 0.2 * t + 1.0, 5.0 + kZ0_m};
    case Kind::kCircular:  // (26)
      return {std::cos(0.4 * t) + 1.0, std::sin(0.4 * t) + 1.0, 5.0 + kZ0_m};
    case Kind::kHelical:  // (27)
      return {std::cos(0.8 * t), std::sin(0.8 * t), 0.4 * t + kZ0_m};
    case Kind::kCyclicHelical:  // (28)
      return {std::cos(1.6 * t), std::sin(1.6 * t), std::sin(0.4 * t) + kZ0_m};
    case Kind::kLemniscate:  // (29)
      return lemniscate(0.4, t, kZ0_m);
    case Kind::kHelicalLemniscate:  // (30)
      return lemniscate(0.8, t, 0.1 * t + kZ0_m);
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
