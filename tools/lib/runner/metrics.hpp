// Tracking-error metrics with the paper's names (Tables 3-6), as the project defines them:
// mse_x/y/z = mean squared per-axis error, mse_t = mean of the Euclidean error (24) (the
// paper's MSE_T column behaves as that, not as a squared quantity), max_* = maxima of |error|
// and of (24). One sample per control period, t = 0 included.
#pragma once

#include <array>
#include <cstdint>

namespace windhover::tools {

struct Metrics {
  double mse_x = 0.0, mse_y = 0.0, mse_z = 0.0, mse_t = 0.0;
  double max_x = 0.0, max_y = 0.0, max_z = 0.0, max_t = 0.0;
  std::uint64_t samples = 0;
};

class MetricsAccumulator {
 public:
  void add(const std::array<double, 3>& position_m, const std::array<double, 3>& reference_m) noexcept;
  [[nodiscard]] Metrics result() const noexcept;

 private:
  std::array<double, 3> sum_sq_{};
  double sum_t_ = 0.0;
  std::array<double, 3> max_abs_{};
  double max_t_ = 0.0;
  std::uint64_t n_ = 0;
};

}  // namespace windhover::tools
