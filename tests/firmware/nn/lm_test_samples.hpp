// What the Levenberg-Marquardt tests share (test_lm_window.cpp, test_lm_batch.cpp): the two
// network sizes and the sine the trainers fit.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "firmware/nn/batch_trainer.hpp"
#include "firmware/nn/mlp.hpp"
#include "firmware/nn/window_trainer.hpp"

namespace windhover::nn::test {

using Tiny = Mlp<double, 1, 3>;   // P = 3 * 3 + 1 = 10
using Small = Mlp<double, 1, 8>;  // P = 25

inline std::vector<Sample<double, 1>> sine_samples(int n) {
  std::vector<Sample<double, 1>> s(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double x = -1.0 + 2.0 * i / (n - 1);
    s[static_cast<std::size_t>(i)].x << x;
    s[static_cast<std::size_t>(i)].target = 0.8 * std::sin(2.5 * x);
  }
  return s;
}

}  // namespace windhover::nn::test
