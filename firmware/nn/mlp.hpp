// A one-hidden-layer perceptron with compile-time sizes: In inputs, Hidden tanh units, one
// linear output (MATLAB feedforwardnet's structure, which the paper uses with 20 units).
//
// The parameters live in one flat vector, so the Levenberg-Marquardt trainer can treat them as
// w in R^P and update them in place. Layout (column-major blocks):
//   [ W1 (Hidden x In) | b1 (Hidden) | w2 (Hidden) | b2 (1) ],   P = Hidden (In + 2) + 1.
// No allocation, no exceptions: every object here is fixed-size.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>

#include "firmware/math/elementary.hpp"

namespace windhover::nn {

template <typename Scalar, int In, int Hidden>
class Mlp {
  static_assert(In >= 1 && Hidden >= 1, "an MLP needs inputs and hidden units");

 public:
  using S = Scalar;
  static constexpr int kInputs = In;
  static constexpr int kHidden = Hidden;
  static constexpr int kParams = Hidden * (In + 2) + 1;
  using Input = Eigen::Matrix<S, In, 1>;
  using Params = Eigen::Matrix<S, kParams, 1>;

  Mlp() noexcept { w_.setZero(); }

  /// y = w2' tanh(W1 x + b1) + b2.
  [[nodiscard]] S forward(const Input& x) const noexcept {
    Eigen::Matrix<S, Hidden, 1> a;
    a.noalias() = w1() * x;
    a += b1();
    return w2().dot(a.unaryExpr([](S v) { return math::tanh(v); })) + b2();
  }

  /// y and dy/dw (the row of the Jacobian for this sample), written into grad.
  template <typename Derived>
  S forward_with_gradient(const Input& x, Eigen::MatrixBase<Derived> const& grad_out) const noexcept {
    auto& grad = const_cast<Eigen::MatrixBase<Derived>&>(grad_out);  // Eigen's idiom for
                                                                     // writable expressions
    Eigen::Matrix<S, Hidden, 1> h;
    h.noalias() = w1() * x;
    h += b1();
    h = h.unaryExpr([](S v) { return math::tanh(v); });
    // dy/dW1(j,i) = w2_j (1 - h_j^2) x_i ; dy/db1_j = w2_j (1 - h_j^2); dy/dw2 = h; dy/db2 = 1.
    const Eigen::Matrix<S, Hidden, 1> delta =
        (w2().array() * (S(1) - h.array().square())).matrix();
    for (int i = 0; i < In; ++i) grad.template segment<Hidden>(i * Hidden) = delta * x(i);
    grad.template segment<Hidden>(kB1) = delta;
    grad.template segment<Hidden>(kW2) = h;
    grad(kB2) = S(1);
    return w2().dot(h) + b2();
  }

  [[nodiscard]] Params& params() noexcept { return w_; }
  [[nodiscard]] const Params& params() const noexcept { return w_; }

  /// Nguyen-Widrow initialisation (the default of MATLAB's feedforwardnet for tanh layers),
  /// driven by a seed so that a flight is reproducible: hidden weight rows of norm
  /// 0.7 Hidden^(1/In), biases spread over [-beta, beta], a small random output layer.
  void initialize(std::uint64_t seed) noexcept {
    std::uint64_t s = seed;
    const S beta = S(0.7) * static_cast<S>(math::root(static_cast<double>(Hidden), In));
    for (int j = 0; j < Hidden; ++j) {
      S norm2 = 0;
      for (int i = 0; i < In; ++i) {
        const S r = uniform(s);
        w1_mut()(j, i) = r;
        norm2 += r * r;
      }
      const S scale = norm2 > S(0) ? beta / std::sqrt(norm2) : S(0);
      for (int i = 0; i < In; ++i) w1_mut()(j, i) *= scale;
      // Evenly spread biases (with jitter), as Nguyen-Widrow spreads the active regions.
      const S spread = Hidden > 1 ? S(2) * static_cast<S>(j) / static_cast<S>(Hidden - 1) - S(1)
                                  : S(0);
      w_(kB1 + j) = beta * (spread + S(0.1) * uniform(s));
    }
    for (int j = 0; j < Hidden; ++j) w_(kW2 + j) = S(0.5) * uniform(s) / static_cast<S>(Hidden);
    w_(kB2) = S(0);
  }

  [[nodiscard]] bool finite() const noexcept { return w_.allFinite(); }

 private:
  static constexpr int kB1 = Hidden * In;
  static constexpr int kW2 = kB1 + Hidden;
  static constexpr int kB2 = kW2 + Hidden;

  [[nodiscard]] Eigen::Map<const Eigen::Matrix<S, Hidden, In>> w1() const noexcept {
    return Eigen::Map<const Eigen::Matrix<S, Hidden, In>>(w_.data());
  }
  [[nodiscard]] Eigen::Map<Eigen::Matrix<S, Hidden, In>> w1_mut() noexcept {
    return Eigen::Map<Eigen::Matrix<S, Hidden, In>>(w_.data());
  }
  [[nodiscard]] auto b1() const noexcept { return w_.template segment<Hidden>(kB1); }
  [[nodiscard]] auto w2() const noexcept { return w_.template segment<Hidden>(kW2); }
  [[nodiscard]] S b2() const noexcept { return w_(kB2); }

  /// Uniform in [-1, 1) from a splitmix64 stream.
  static S uniform(std::uint64_t& state) noexcept {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return static_cast<S>(static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0);
  }

  Params w_;
};

}  // namespace windhover::nn
