// Levenberg-Marquardt for the fixed-size MLP on a short window of samples, one iteration at a
// time, in place, in a workspace sized at compile time (no allocation, no exceptions).
//
// A step for N samples and P parameters is dw = -(J'J + mu I)^-1 J'e (P x P normal
// equations) or, the same step, dw = -J'(JJ' + mu I)^-1 e (N x N). The trainer picks the form
// by the sizes at compile time: an online window of a few samples is far cheaper in the N x N
// form (an 8 x 8 solve instead of 121 x 121).
//
// mu adaptation follows MATLAB's trainlm: start at mu = 0.001 (each call, as each call of
// MATLAB's train() does), multiply by 10 and retry after a step that does not lower the error,
// give up above 1e10. The solve uses Eigen's LDLT: on a fixed-size matrix it allocates nothing
// (Eigen's LLT takes blocked paths that reference malloc).
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "firmware/nn/lm_config.hpp"
#include "firmware/nn/sample.hpp"

namespace windhover::nn {

/// One LM iteration at a time on a window of up to N samples.
template <typename Net, int N>
class WindowTrainer {
 public:
  using S = typename Net::S;
  static constexpr int P = Net::kParams;
  static constexpr bool kSampleForm = N < P;  ///< N x N form when the window is short
  using SampleT = Sample<S, Net::kInputs>;

  struct Result {
    LmOutcome outcome = LmOutcome::kNoImprovement;
    S sse_before = 0;
    S sse_after = 0;
    int trials = 0;
  };

  /// One iteration on samples [0, n), n <= N; mu starts at cfg.mu_init, as each call of
  /// MATLAB's train() does.
  Result iterate(Net& net, const SampleT* samples, int n, const LmConfig& cfg) noexcept {
    Result r;
    if (n <= 0) return r;
    if (n > N) n = N;
    // Rows past n stay zero: they add nothing to J'J or J'e, and in the N x N form their
    // block of (JJ' + mu I) is mu I, which the solve leaves at zero.
    J_.setZero();
    e_.setZero();
    for (int i = 0; i < n; ++i) {
      e_(i) = net.forward_with_gradient(samples[i].x, J_.row(i).transpose()) - samples[i].target;
    }
    r.sse_before = e_.squaredNorm();
    if (!(r.sse_before == r.sse_before) || !J_.allFinite()) {
      r.outcome = LmOutcome::kNonFinite;
      return r;
    }
    if constexpr (kSampleForm) {
      JJt_.noalias() = J_ * J_.transpose();
    } else {
      JJt_.noalias() = J_.transpose() * J_;
      g_.noalias() = J_.transpose() * e_;
    }
    w0_ = net.params();
    S mu = static_cast<S>(cfg.mu_init);
    for (int t = 0; t < cfg.max_trials; ++t) {
      ++r.trials;
      A_ = JJt_;
      A_.diagonal().array() += mu;
      ldlt_.compute(A_);
      if constexpr (kSampleForm) {
        z_ = ldlt_.solve(e_);
        dw_.noalias() = -(J_.transpose() * z_);
      } else {
        dw_ = -ldlt_.solve(g_);
      }
      if (!dw_.allFinite()) {
        net.params() = w0_;
        r.outcome = LmOutcome::kNonFinite;
        return r;
      }
      net.params() = w0_ + dw_;
      const S sse = sum_squared_error(net, samples, n);
      if (sse < r.sse_before) {
        r.sse_after = sse;
        r.outcome = LmOutcome::kImproved;
        return r;
      }
      mu *= static_cast<S>(cfg.mu_inc);
      if (mu > static_cast<S>(cfg.mu_max)) {
        net.params() = w0_;
        r.sse_after = r.sse_before;
        r.outcome = LmOutcome::kMuLimit;
        return r;
      }
    }
    net.params() = w0_;
    r.sse_after = r.sse_before;
    r.outcome = LmOutcome::kNoImprovement;
    return r;
  }

 private:
  static constexpr int K = kSampleForm ? N : P;
  Eigen::Matrix<S, N, P> J_;
  Eigen::Matrix<S, N, 1> e_;
  Eigen::Matrix<S, K, K> JJt_;
  Eigen::Matrix<S, K, K> A_;
  Eigen::LDLT<Eigen::Matrix<S, K, K>> ldlt_;
  Eigen::Matrix<S, K, 1> z_;
  Eigen::Matrix<S, P, 1> g_;
  typename Net::Params dw_;
  typename Net::Params w0_;
};

}  // namespace windhover::nn
