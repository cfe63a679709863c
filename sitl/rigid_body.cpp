#include "sitl/rigid_body.hpp"

#include <cmath>

namespace windhover::sitl {

StateDerivative derivative(const State& x, const Forces& f, const Airframe& v) noexcept {
  const double phi = x.att_rad[0];
  const double theta = x.att_rad[1];
  const double p = x.rate_radps[0];
  const double q = x.rate_radps[1];
  const double r = x.rate_radps[2];
  const double thrust_acc = v.thrust_coeff_Ns2 * f.u[0] / f.mass_kg;  // b u1 / m

  StateDerivative d;
  d.vel_mps = x.vel_mps;
  d.acc_mps2[0] = -f.dist_mps2[0] - std::sin(theta) * std::cos(phi) * thrust_acc;           // (37)
  d.acc_mps2[1] = -f.dist_mps2[1] + std::sin(phi) * thrust_acc;                             // (38)
  d.acc_mps2[2] = -f.dist_mps2[2] - kGravity_mps2 +
                  std::cos(theta) * std::cos(phi) * thrust_acc;                             // (39)
  d.rate_radps = x.rate_radps;
  const double lb = v.arm_m * v.thrust_coeff_Ns2;
  d.ang_acc_radps2[0] = q * r * (v.iyy_kgm2 - v.izz_kgm2) / v.ixx_kgm2 + lb / v.ixx_kgm2 * f.u[1];  // (10)
  d.ang_acc_radps2[1] = p * r * (v.izz_kgm2 - v.ixx_kgm2) / v.iyy_kgm2 + lb / v.iyy_kgm2 * f.u[2];  // (11)
  d.ang_acc_radps2[2] = p * q * (v.ixx_kgm2 - v.iyy_kgm2) / v.izz_kgm2 +
                        v.drag_coeff_Nms2 / v.izz_kgm2 * f.u[3];                                  // (12)
  return d;
}

State advance(const State& x, const StateDerivative& d, double h) noexcept {
  State y;
  for (std::size_t i = 0; i < 3; ++i) {
    y.pos_m[i] = x.pos_m[i] + h * d.vel_mps[i];
    y.vel_mps[i] = x.vel_mps[i] + h * d.acc_mps2[i];
    y.att_rad[i] = x.att_rad[i] + h * d.rate_radps[i];
    y.rate_radps[i] = x.rate_radps[i] + h * d.ang_acc_radps2[i];
  }
  return y;
}

}  // namespace windhover::sitl
