#include "firmware/control/bumpless.hpp"

#include "firmware/control/vehicle.hpp"

namespace windhover::control {

math::Guarded<Real> handed_over_rz_mps2(Real rz_mps2, Real old_mass_kg, Real new_mass_kg) noexcept {
  if (!(new_mass_kg > Real(0.0))) return {rz_mps2, true};
  return {(rz_mps2 + kGravity_mps2) * (old_mass_kg / new_mass_kg) - kGravity_mps2, false};
}

}  // namespace windhover::control
