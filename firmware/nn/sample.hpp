// Training samples and the fixed map between physical units and the network's [-1, 1] range.
#pragma once

#include <Eigen/Core>

namespace windhover::nn {

/// One element {inputs, target} of a training set, both already normalised.
template <typename Scalar, int In>
struct Sample {
  Eigen::Matrix<Scalar, In, 1> x;
  Scalar target;
};

/// Linear map of [lo, hi] onto [-1, 1] (MATLAB's mapminmax), with the range fixed from the
/// physical limits of the signal rather than from the data, because the offline window
/// (the first 2 s) never spans the payload or the wind that come later: a range taken from
/// that data would put every later value far outside [-1, 1].
struct Range {
  double lo = -1.0;
  double hi = 1.0;
  [[nodiscard]] constexpr double to_unit(double v) const noexcept {
    return 2.0 * (v - lo) / (hi - lo) - 1.0;
  }
  [[nodiscard]] constexpr double from_unit(double u) const noexcept {
    return lo + 0.5 * (u + 1.0) * (hi - lo);
  }
};

}  // namespace windhover::nn
