// What an estimator slot gives the controller for one control sample, and the truth a SITL
// plant can publish: plain values, apart from the estimators that make them.
#pragma once

#include "firmware/math/real.hpp"

namespace windhover::estimation {

struct Estimates {
  Real mass_kg = 0.0;
  Real dist_x_mps2 = 0.0;  ///< dist_w X of (37): the controller adds it to rX in (20)
  Real dist_y_mps2 = 0.0;  ///< dist_w Y of (38)
  /// mass_kg is an adapting estimate (neuro: the trained mass network, or from the first
  /// period with a bootstrap), not the nominal value: the flight task hands the Z integrator
  /// over when this changes (docs/model.md, "Hand-over of the Z integrator";
  /// control/bumpless.hpp).
  bool mass_learned = false;
  /// neuro: the trained mass network's share of mass_kg, 0 .. 1 (the rest is the bootstrap's;
  /// estimation/bootstrap.hpp).
  Real mass_network_share = 0.0;
};

/// The disturbance truth a SITL plant can publish (never present on a real aircraft).
struct Truth {
  Real mass_kg = 0.0;
  Real dist_x_mps2 = 0.0;
  Real dist_y_mps2 = 0.0;
  Real dist_z_mps2 = 0.0;
};

}  // namespace windhover::estimation
