#include "firmware/control/hold_descent.hpp"

#include "firmware/control/vehicle.hpp"

namespace windhover::control {

HoldCommand HoldDescent::update(const std::array<Real, 3>& vel_mps, Real z_integral_mps2,
                                bool integrate) noexcept {
  const Real k = gains_.velocity_gain_ps;
  const Real vz_err = -gains_.descent_mps - vel_mps[2];
  if (integrate) {
    integral_mps2_ += gains_.velocity_integral_ps2 * ts_s_ * vz_err;
    const Real lim = kGravity_mps2;
    integral_mps2_ = integral_mps2_ > lim ? lim : (integral_mps2_ < -lim ? -lim : integral_mps2_);
  }
  return {-k * vel_mps[0], -k * vel_mps[1], k * vz_err + integral_mps2_ + z_integral_mps2};
}

}  // namespace windhover::control
