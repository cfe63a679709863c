// The ground under the plant: a clamp at z = 0 (z is up), not a spring, as the SITL plants of
// PX4 (jMAVSim) and ArduPilot do it. After every integration step: a vehicle at or below the
// contact height that moves down is put back on the ground with its vertical velocity
// removed; the impulse the ground gave (per unit mass) bounds the Coulomb friction that
// slows its horizontal motion and, at the rim of the airframe, its rotation. Nothing enters
// the ground, and a vehicle left on it comes to rest. The contact force acts on the body like
// any other, so the accelerometer (the mean of dv/dt over a period) sees it: zero at rest on
// the ground, a deceleration at touchdown.
#pragma once

#include "sitl/rigid_body.hpp"

namespace windhover::sitl {

struct GroundParams {
  double contact_height_m = 1e-3;   ///< ArduPilot's on_ground(): height <= 1 mm is contact
  double friction_coeff = 0.5;      ///< Coulomb friction between the landing gear and the ground
  double rim_radius_m = 0.232;      ///< where friction acts against rotation (the arm length l)
  double landed_speed_mps = 0.05;   ///< at rest below this speed ...
  double landed_rate_radps = 0.05;  ///< ... and this rotation rate on every axis
};

/// What the ground saw of the flight (windhover-sim --json "ground").
struct GroundContact {
  bool contact = false;          ///< on the ground after the last step
  bool landed = false;           ///< on the ground and at rest
  bool touched = false;          ///< touched the ground at least once
  double first_contact_s = 0.0;  ///< time of the first touchdown (valid when touched)
  double impact_speed_mps = 0.0; ///< speed at the first touchdown (valid when touched)
  unsigned long long contact_steps = 0;  ///< integration steps that ended in contact
};

class Ground {
 public:
  explicit Ground(const GroundParams& params = {}) noexcept : p_(params) {}

  /// Applies the contact to x, the state at t0_s + h_s after an integration step of h_s from
  /// `before`. h_s = 0 settles an initial state (no friction, nothing counted as impact).
  void apply(const State& before, double t0_s, double h_s, State& x) noexcept;

  [[nodiscard]] const GroundContact& contact() const noexcept { return c_; }
  [[nodiscard]] const GroundParams& params() const noexcept { return p_; }

 private:
  GroundParams p_;
  GroundContact c_{};
};

}  // namespace windhover::sitl
