#include "sitl/ground.hpp"

#include <algorithm>
#include <cmath>

namespace windhover::sitl {

namespace {
/// Reduces |v| by up to dv without reversing it.
double slowed(double v, double dv) noexcept {
  if (std::abs(v) <= dv) return 0.0;
  return v > 0.0 ? v - dv : v + dv;
}
}  // namespace

void Ground::apply(const State& before, double t0_s, double h_s, State& x) noexcept {
  const double z = x.pos_m[2];
  const double vz = x.vel_mps[2];
  const bool pressed = z <= p_.contact_height_m && vz <= 0.0;
  if (!pressed && z > 0.0) {
    c_.contact = false;
    c_.landed = false;
    return;
  }
  // Either moving down at (or under) the contact height, or lifting off from below the
  // surface: no penetration in both cases; only the first is pressed against the ground.
  x.pos_m[2] = pressed ? 0.0 : std::max(z, 0.0);
  const double impulse_mps = pressed ? -vz : 0.0;  // normal impulse per unit mass
  if (pressed) x.vel_mps[2] = 0.0;
  if (!c_.touched && h_s > 0.0) {
    c_.touched = true;
    // Linear interpolation of the crossing of the contact height within the step.
    const double z0 = before.pos_m[2] - p_.contact_height_m;
    const double z1 = z - p_.contact_height_m;
    const double frac = z0 > 0.0 && z0 - z1 > 0.0 ? std::clamp(z0 / (z0 - z1), 0.0, 1.0) : 1.0;
    c_.first_contact_s = t0_s + frac * h_s;
    c_.impact_speed_mps = std::hypot(x.vel_mps[0], x.vel_mps[1], vz);
  } else if (!c_.touched) {
    c_.touched = true;  // starts on the ground: touched at t0, at rest
    c_.first_contact_s = t0_s;
    c_.impact_speed_mps = 0.0;
  }
  // Coulomb friction: the horizontal impulse is at most mu times the normal one, along the
  // sliding direction; at the rim the same bound stops the rotation.
  const double dv = p_.friction_coeff * impulse_mps;
  const double vh = std::hypot(x.vel_mps[0], x.vel_mps[1]);
  if (vh <= dv) {
    x.vel_mps[0] = 0.0;
    x.vel_mps[1] = 0.0;
  } else if (dv > 0.0) {
    const double k = (vh - dv) / vh;
    x.vel_mps[0] *= k;
    x.vel_mps[1] *= k;
  }
  const double dw = dv / p_.rim_radius_m;
  for (double& w : x.rate_radps) w = slowed(w, dw);

  c_.contact = true;
  ++c_.contact_steps;
  const double speed = std::hypot(x.vel_mps[0], x.vel_mps[1], x.vel_mps[2]);
  bool still = speed < p_.landed_speed_mps;
  for (const double w : x.rate_radps) still = still && std::abs(w) < p_.landed_rate_radps;
  c_.landed = still;
}

}  // namespace windhover::sitl
