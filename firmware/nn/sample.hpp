// Training samples and the fixed map between physical units and the network's [-1, 1] range.
#pragma once

#include <Eigen/Core>

#include "firmware/math/real.hpp"

namespace windhover::nn {

/// One element {inputs, target} of a training set, both already normalised.
template <typename Scalar, int In>
struct Sample {
  Eigen::Matrix<Scalar, In, 1> x;
  Scalar target;
};

/// The sum of squared errors of net over the samples [0, n): the error both LM trainers lower.
template <typename Net>
typename Net::S sum_squared_error(const Net& net, const Sample<typename Net::S, Net::kInputs>* s,
                                  int n) noexcept {
  typename Net::S sse = 0;
  for (int i = 0; i < n; ++i) {
    const typename Net::S e = net.forward(s[i].x) - s[i].target;
    sse += e * e;
  }
  return sse;
}

/// Linear map of [lo, hi] onto [-1, 1] (MATLAB's mapminmax), with the range fixed from the
/// physical limits of the signal rather than from the data, because the offline window
/// (the first 2 s) never spans the payload or the wind that come later: a range taken from
/// that data would put every later value far outside [-1, 1].
struct Range {
  Real lo = -Real(1.0);
  Real hi = 1.0;
  [[nodiscard]] constexpr Real to_unit(Real v) const noexcept {
    return Real(2.0) * (v - lo) / (hi - lo) - Real(1.0);
  }
  [[nodiscard]] constexpr Real from_unit(Real u) const noexcept {
    return lo + Real(0.5) * (u + Real(1.0)) * (hi - lo);
  }
};

}  // namespace windhover::nn
