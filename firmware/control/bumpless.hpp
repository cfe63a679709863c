// Bumpless transfers of the cascade: what keeps a command continuous when something the
// controller rests on changes under it.
//
// - The mass hand-over (docs/model.md, "Hand-over of the Z integrator"): while the mass
//   estimate was the nominal value, the Z integrator has learnt the weight the controller did
//   not know; when the trained network's estimate takes over (or a reset hands back), the Z
//   command is shifted so that (18) gives the same collective as the old estimate would:
//   m_old (rZ + g) = m_new (rZ' + g).
// - The D-term rebase (docs/failsafe.md): the D terms take measured rates (control/pid.hpp),
//   so no measured value is differenced across a gap; after a tick the task did not observe
//   (or predicted), the attitude loop takes this sample's rates alone instead of their mean
//   with the last ones (AttitudeController::rebase).
#pragma once

#include "firmware/math/guarded.hpp"
#include "firmware/math/real.hpp"

namespace windhover::control {

/// rZ' [m/s^2] with m_old (rZ + g) = m_new (rZ' + g). Guarded division by the new estimate:
/// a new mass that is not positive (or not a number) keeps rZ (intervened).
math::Guarded<Real> handed_over_rz_mps2(Real rz_mps2, Real old_mass_kg, Real new_mass_kg) noexcept;

}  // namespace windhover::control
