// The fixed-size MLP: its analytic parameter gradient against central finite differences, and
// reproducible initialisation.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/nn/mlp.hpp"

namespace {

using Net = windhover::nn::Mlp<double, 4, 20>;

TEST(Mlp, ParameterCountMatchesLayout) {
  static_assert(Net::kParams == 20 * 4 + 20 + 20 + 1);
  EXPECT_EQ(Net::kParams, 121);
}

TEST(Mlp, GradientMatchesFiniteDifferences) {
  Net net;
  net.initialize(7);
  // Give the output layer weights of order one so every gradient entry is exercised.
  for (int j = 0; j < 20; ++j) net.params()(100 + j) = 0.3 * std::sin(1.0 + j);
  Net::Input x;
  x << 0.3, -0.7, 0.1, 0.9;
  Net::Params grad = Net::Params::Zero();
  const double y = net.forward_with_gradient(x, grad);
  EXPECT_NEAR(y, net.forward(x), 1e-14);
  const double h = 1e-6;
  for (int p = 0; p < Net::kParams; ++p) {
    Net plus = net;
    Net minus = net;
    plus.params()(p) += h;
    minus.params()(p) -= h;
    const double fd = (plus.forward(x) - minus.forward(x)) / (2 * h);
    EXPECT_NEAR(grad(p), fd, 1e-7) << "parameter " << p;
  }
}

TEST(Mlp, InitialisationIsReproducibleAndSeedDependent) {
  Net a, b, c;
  a.initialize(42);
  b.initialize(42);
  c.initialize(43);
  EXPECT_EQ(a.params(), b.params());
  EXPECT_NE(a.params(), c.params());
  EXPECT_TRUE(a.finite());
  // Nguyen-Widrow: every hidden weight row has norm 0.7 * H^(1/In).
  const double beta = 0.7 * std::pow(20.0, 1.0 / 4.0);
  for (int j = 0; j < 20; ++j) {
    double n2 = 0;
    for (int i = 0; i < 4; ++i) n2 += a.params()(i * 20 + j) * a.params()(i * 20 + j);
    EXPECT_NEAR(std::sqrt(n2), beta, 1e-12);
  }
}

TEST(Mlp, NonFiniteWeightsAreDetected) {
  Net net;
  net.initialize(1);
  net.params()(5) = std::nan("");
  EXPECT_FALSE(net.finite());
}

}  // namespace
