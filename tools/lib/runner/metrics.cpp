#include "tools/lib/runner/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace windhover::tools {

void MetricsAccumulator::add(const std::array<double, 3>& p, const std::array<double, 3>& r) noexcept {
  double sq = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double e = p[i] - r[i];
    sum_sq_[i] += e * e;
    sq += e * e;
    max_abs_[i] = std::max(max_abs_[i], std::fabs(e));
  }
  const double et = std::sqrt(sq);  // (24)
  sum_t_ += et;
  max_t_ = std::max(max_t_, et);
  ++n_;
}

Metrics MetricsAccumulator::result() const noexcept {
  Metrics m;
  m.samples = n_;
  if (n_ == 0) return m;
  const double n = static_cast<double>(n_);
  m.mse_x = sum_sq_[0] / n;
  m.mse_y = sum_sq_[1] / n;
  m.mse_z = sum_sq_[2] / n;
  m.mse_t = sum_t_ / n;
  m.max_x = max_abs_[0];
  m.max_y = max_abs_[1];
  m.max_z = max_abs_[2];
  m.max_t = max_t_;
  return m;
}

}  // namespace windhover::tools
