// Levenberg-Marquardt window trainer: it fits a window in a few iterations, in double and in
// single precision (an FPU without double). The step forms and refusals: test_lm_window.cpp.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "tests/firmware/nn/lm_test_samples.hpp"

namespace {

using windhover::nn::LmConfig;
using windhover::nn::Sample;
using windhover::nn::WindowTrainer;
using windhover::nn::test::sine_samples;
using windhover::nn::test::Tiny;

TEST(WindowTrainer, FitsTheWindowInAFewIterations) {
  const auto samples = sine_samples(6);
  Tiny net;
  net.initialize(11);
  WindowTrainer<Tiny, 6> t;
  double first = 0, last = 0;
  for (int k = 0; k < 20; ++k) {
    const auto r = t.iterate(net, samples.data(), 6, LmConfig{});
    if (k == 0) first = r.sse_before;
    last = r.sse_after;
  }
  EXPECT_LT(last, 1e-3 * first);
}

// The trainers are scalar-generic: a single-precision network (for an FPU without double)
// trains the same way.
TEST(WindowTrainer, SinglePrecisionNetworkTrains) {
  using F = windhover::nn::Mlp<float, 1, 3>;
  std::vector<Sample<float, 1>> s(4);
  for (int i = 0; i < 4; ++i) {
    s[static_cast<std::size_t>(i)].x << -0.75f + 0.5f * static_cast<float>(i);
    s[static_cast<std::size_t>(i)].target = 0.5f * s[static_cast<std::size_t>(i)].x(0);
  }
  F net;
  net.initialize(2);
  WindowTrainer<F, 4> t;
  float first = 0.0f, last = 0.0f;
  for (int k = 0; k < 10; ++k) {
    const auto r = t.iterate(net, s.data(), 4, LmConfig{});
    if (k == 0) first = r.sse_before;
    last = r.sse_after;
  }
  EXPECT_LT(last, 1e-3f * first);
}

}  // namespace
