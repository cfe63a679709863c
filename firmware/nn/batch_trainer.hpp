// Batch Levenberg-Marquardt for the fixed-size MLP over a stored data set (the offline
// training over the first 2 s, N = 200 > P), in place, in a workspace sized at compile time (no
// allocation, no exceptions).
//
// The P x P form dw = -(J'J + mu I)^-1 J'e: J'J is accumulated in chunks of rows, so J is never
// held; the work is cut into units (nn::BatchSchedule) so that a control tick does a bounded
// amount of it (docs/estimators.md, docs/timing.md).
//
// mu adaptation follows MATLAB's trainlm: start at mu = 0.001, divide by 10 after a step that
// lowers the error, multiply by 10 and retry after one that does not, give up above 1e10. The
// coarse cut solves with Eigen's LDLT: on a fixed-size matrix it allocates nothing (Eigen's LLT
// takes blocked paths that reference malloc); the fine cut with its own resumable LDL'.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <limits>

#include "firmware/nn/lm_config.hpp"
#include "firmware/nn/sample.hpp"

namespace windhover::nn {

/// Batch LM over a stored data set (P x P form), cut into bounded work units:
///   accumulate R rows of J'J, J'e and the error  (one unit per chunk),
///   factor and solve (J'J + mu I) dw = -J'e       (one unit),
///   evaluate the trial error, R rows at a time    (one unit per chunk).
/// Start with start(), then call work(units) once per tick until done().
template <typename Net, int R>
class BatchTrainer {
 public:
  using S = typename Net::S;
  static constexpr int P = Net::kParams;
  static constexpr int kRowsPerUnit = R;
  using SampleT = Sample<S, Net::kInputs>;

  enum class Phase : std::uint8_t { kIdle, kAccumulate, kSolve, kTrial, kDone };

  struct Stats {
    int epochs = 0;          ///< accepted steps
    int solves = 0;
    S sse_initial = 0;
    S sse_final = 0;
    LmOutcome last = LmOutcome::kNoImprovement;
  };

  void start(Net& net, const SampleT* data, int n, const LmConfig& cfg,
             const BatchSchedule& schedule = BatchSchedule{}) noexcept {
    net_ = &net;
    data_ = data;
    n_ = n;
    cfg_ = cfg;
    fine_ = schedule.fine();
    defer_end_ = schedule.tick_budget > 0;
    col_ = 0;
    solve_started_ = false;
    acc_rows_ = clamp_rows(schedule.accumulate_rows);
    trial_rows_ = clamp_rows(schedule.trial_rows);
    factor_macs_ = schedule.factor_macs > 0 ? schedule.factor_macs : P * P * P;
    mu_ = static_cast<S>(cfg.mu_init);
    stats_ = Stats{};
    begin_epoch();
    phase_ = n > 0 ? Phase::kAccumulate : Phase::kDone;
  }

  /// Does up to `units` units of work; returns true when training has finished.
  bool work(int units) noexcept {
    for (int u = 0; u < units && phase_ != Phase::kDone && phase_ != Phase::kIdle; ++u) unit();
    return done();
  }

  [[nodiscard]] bool done() const noexcept { return phase_ == Phase::kDone; }
  [[nodiscard]] Phase phase() const noexcept { return phase_; }

  /// An upper bound on the next unit's cost (fine cut; the weights of c), from the rows and
  /// multiply-adds it will do. 0 when there is nothing to do.
  [[nodiscard]] long next_unit_cost(const UnitCosts& c) const noexcept {
    switch (phase_) {
      case Phase::kAccumulate: {
        if (row_ >= n_) return c.accumulate_end;  // the end of the pass as a unit of its own
        const int rows = (n_ - row_) < acc_rows_ ? (n_ - row_) : acc_rows_;
        return rows * c.accumulate_row + (!defer_end_ && row_ + rows >= n_ ? c.accumulate_end : 0);
      }
      case Phase::kTrial: {
        if (row_ >= n_) return c.trial_end;
        const int rows = (n_ - row_) < trial_rows_ ? (n_ - row_) : trial_rows_;
        return rows * c.trial_row + (!defer_end_ && row_ + rows >= n_ ? c.trial_end : 0);
      }
      case Phase::kSolve: {
        // solve_part does steps up to factor_macs_, at least one whole step.
        const long first = !mirrored_ ? static_cast<long>(P) * (P - 1) / 2
                           : col_ < P ? static_cast<long>(col_) * (P - col_) + 1
                                      : static_cast<long>(P) * (P - 1);
        const long macs = first > factor_macs_ ? first : factor_macs_;
        // ... plus, if this unit may finish the solve, what the step and the trial's start cost
        // beyond the multiply-adds.
        long rest = static_cast<long>(P) * (P - 1);  // the substitutions
        if (!mirrored_) rest += static_cast<long>(P) * (P - 1) / 2;
        for (int j = mirrored_ ? col_ : 0; j < P; ++j) rest += static_cast<long>(j) * (P - j) + 1;
        return macs * c.factor_mac + (rest <= macs ? c.trial_end : 0);
      }
      case Phase::kIdle:
      case Phase::kDone: break;
    }
    return 0;
  }
  [[nodiscard]] const Stats& stats() const noexcept { return stats_; }
  void reset() noexcept { phase_ = Phase::kIdle; }

 private:
  static int clamp_rows(int rows) noexcept { return rows <= 0 || rows > R ? R : rows; }

  void begin_epoch() noexcept {
    diag_stale_ = true;
    mirrored_ = false;
    H_.setZero();
    g_.setZero();
    sse_ = 0;
    row_ = 0;
  }

  void unit() noexcept {
    switch (phase_) {
      case Phase::kAccumulate:
        if (!fine_) accumulate_chunk();
        else if (row_ >= n_) end_accumulate();  // deferred (packing)
        else accumulate_rows();
        break;
      case Phase::kSolve: fine_ ? solve_part() : solve(); break;
      case Phase::kTrial:
        if (!fine_) trial_chunk();
        else if (row_ >= n_) end_trial();
        else trial_rows();
        break;
      case Phase::kIdle:
      case Phase::kDone: break;
    }
  }

  void accumulate_chunk() noexcept {
    const int rows = (n_ - row_) < R ? (n_ - row_) : R;
    Jc_.setZero();
    ec_.setZero();
    for (int i = 0; i < rows; ++i) {
      const SampleT& s = data_[row_ + i];
      ec_(i) = net_->forward_with_gradient(s.x, Jc_.row(i).transpose()) - s.target;
    }
    H_.template selfadjointView<Eigen::Lower>().rankUpdate(Jc_.transpose());
    g_.noalias() += Jc_.transpose() * ec_;
    sse_ += ec_.squaredNorm();
    row_ += rows;
    if (row_ < n_) return;
    end_accumulate();
  }

  /// Fine cut: acc_rows_ rows of J'J's lower triangle, J'e and the error. Every element sums
  /// its rows in row order (four rows per pass through H to keep H's element in a register),
  /// so the result does not depend on how many rows a unit takes.
  void accumulate_rows() noexcept {
    const int rows = (n_ - row_) < acc_rows_ ? (n_ - row_) : acc_rows_;
    for (int r = 0; r < rows; ++r) {
      const SampleT& s = data_[row_ + r];
      ec_(r) = net_->forward_with_gradient(s.x, Jc_.row(r).transpose()) - s.target;
    }
    S* h = H_.data();
    const S* jc = Jc_.data();  // Jc_(r, i) at r + i R
    int r = 0;
    for (; r + 4 <= rows; r += 4) {
      for (int c = 0; c < P; ++c) {
        const S* a = jc + static_cast<std::ptrdiff_t>(c) * R + r;
        const S a0 = a[0], a1 = a[1], a2 = a[2], a3 = a[3];
        S* col = h + static_cast<std::ptrdiff_t>(c) * P;
        for (int i = c; i < P; ++i) {
          const S* b = jc + static_cast<std::ptrdiff_t>(i) * R + r;
          S v = col[i];
          v += b[0] * a0;
          v += b[1] * a1;
          v += b[2] * a2;
          v += b[3] * a3;
          col[i] = v;
        }
      }
    }
    for (; r < rows; ++r) {
      for (int c = 0; c < P; ++c) {
        const S a0 = jc[static_cast<std::ptrdiff_t>(c) * R + r];
        S* col = h + static_cast<std::ptrdiff_t>(c) * P;
        for (int i = c; i < P; ++i) col[i] += jc[static_cast<std::ptrdiff_t>(i) * R + r] * a0;
      }
    }
    for (int rr = 0; rr < rows; ++rr) {
      const S e = ec_(rr);
      for (int c = 0; c < P; ++c) g_(c) += Jc_(rr, c) * e;
      sse_ += e * e;
    }
    row_ += rows;
    if (row_ < n_ || defer_end_) return;  // packing: the end is the next unit
    end_accumulate();
  }

  void end_accumulate() noexcept {
    if (stats_.epochs == 0 && stats_.solves == 0) stats_.sse_initial = sse_;
    stats_.sse_final = sse_;
    if (!(sse_ == sse_) || !H_.allFinite()) {
      finish(LmOutcome::kNonFinite);
      return;
    }
    if (g_.template lpNorm<Eigen::Infinity>() < static_cast<S>(cfg_.min_gradient)) {
      finish(LmOutcome::kImproved);
      return;
    }
    phase_ = Phase::kSolve;
  }

  void solve() noexcept {
    ++stats_.solves;
    // LDLT reads the lower triangle only; H's own diagonal is kept aside, so no second P x P
    // matrix is needed for J'J + mu I.
    if (diag_stale_) {
      diag_ = H_.diagonal();
      diag_stale_ = false;
    }
    H_.diagonal() = diag_.array() + mu_;
    ldlt_.compute(H_);
    dw_ = -ldlt_.solve(g_);
    if (!dw_.allFinite()) {
      finish(LmOutcome::kNonFinite);
      return;
    }
    w0_ = net_->params();
    net_->params() = w0_ + dw_;
    trial_sse_ = 0;
    row_ = 0;
    phase_ = Phase::kTrial;
  }

  /// Fine cut: (J'J + mu I) dw = -J'e by a resumable LDL' (no pivoting: the matrix is
  /// symmetric positive definite for mu > 0). J'J stays in the upper triangle (mirrored once
  /// per epoch), the factor L (unit lower, strictly below the diagonal) and D overwrite the
  /// lower one, so a retry with a larger mu refactors from the upper triangle. One unit does
  /// steps (the mirror, one column each, the substitutions) until factor_macs_ multiply-adds
  /// are spent, at least one step.
  void solve_part() noexcept {
    S* h = H_.data();
    const auto at = [h](int i, int k) -> S& { return h[i + static_cast<std::ptrdiff_t>(k) * P]; };
    if (!solve_started_) {
      ++stats_.solves;
      solve_started_ = true;
    }
    long budget = factor_macs_;
    bool first = true;
    while (true) {
      long cost = 0;
      if (!mirrored_) {
        cost = static_cast<long>(P) * (P - 1) / 2;
      } else if (col_ < P) {
        cost = static_cast<long>(col_) * (P - col_) + 1;
      } else {
        cost = static_cast<long>(P) * (P - 1);
      }
      if (!first && cost > budget) return;
      first = false;
      budget -= cost;
      if (!mirrored_) {
        for (int c = 0; c < P; ++c)
          for (int i = c + 1; i < P; ++i) at(c, i) = at(i, c);
        mirrored_ = true;
        if (diag_stale_) {
          diag_ = H_.diagonal();
          diag_stale_ = false;
        }
        continue;
      }
      if (col_ < P) {
        const int jj = col_;
        S dj = diag_(jj) + mu_;
        for (int k = 0; k < jj; ++k) {
          v_(k) = at(jj, k) * d_(k);
          dj -= at(jj, k) * v_(k);
        }
        if (!(dj > S(0)) || !(dj < std::numeric_limits<S>::infinity())) {
          reject_step();  // no usable factor: as a step that did not lower the error
          return;
        }
        d_(jj) = dj;
        for (int i = jj + 1; i < P; ++i) at(i, jj) = at(jj, i);
        for (int k = 0; k < jj; ++k) {
          const S vk = v_(k);
          for (int i = jj + 1; i < P; ++i) at(i, jj) -= at(i, k) * vk;
        }
        for (int i = jj + 1; i < P; ++i) at(i, jj) /= dj;
        ++col_;
        continue;
      }
      // L D L' dw = -g: forward (column by column), diagonal, backward.
      for (int i = 0; i < P; ++i) dw_(i) = -g_(i);
      for (int k = 0; k < P; ++k) {
        const S yk = dw_(k);
        for (int i = k + 1; i < P; ++i) dw_(i) -= at(i, k) * yk;
      }
      for (int i = 0; i < P; ++i) dw_(i) /= d_(i);
      for (int jj = P - 1; jj >= 0; --jj) {
        S x = dw_(jj);
        for (int i = jj + 1; i < P; ++i) x -= at(i, jj) * dw_(i);
        dw_(jj) = x;
      }
      col_ = 0;
      solve_started_ = false;
      if (!dw_.allFinite()) {
        finish(LmOutcome::kNonFinite);
        return;
      }
      w0_ = net_->params();
      net_->params() = w0_ + dw_;
      trial_sse_ = 0;
      row_ = 0;
      phase_ = Phase::kTrial;
      return;
    }
  }

  /// Fine cut: trial_rows_ rows of the trial error, summed in row order.
  void trial_rows() noexcept {
    const int rows = (n_ - row_) < trial_rows_ ? (n_ - row_) : trial_rows_;
    for (int r = 0; r < rows; ++r) {
      const SampleT& s = data_[row_ + r];
      const S e = net_->forward(s.x) - s.target;
      trial_sse_ += e * e;
    }
    row_ += rows;
    if (row_ < n_ || defer_end_) return;
    end_trial();
  }

  /// The factorisation failed: as a rejected step (larger mu, same J'J), weights unchanged.
  void reject_step() noexcept {
    col_ = 0;
    solve_started_ = false;
    mu_ *= static_cast<S>(cfg_.mu_inc);
    if (mu_ > static_cast<S>(cfg_.mu_max)) finish(stats_.epochs > 0 ? LmOutcome::kImproved : LmOutcome::kMuLimit);
  }

  void trial_chunk() noexcept {
    const int rows = (n_ - row_) < R ? (n_ - row_) : R;
    trial_sse_ += sum_squared_error(*net_, data_ + row_, rows);
    row_ += rows;
    if (row_ < n_) return;
    end_trial();
  }

  void end_trial() noexcept {
    if (trial_sse_ < sse_) {
      ++stats_.epochs;
      stats_.sse_final = trial_sse_;
      mu_ *= static_cast<S>(cfg_.mu_dec);
      if (stats_.epochs >= cfg_.max_epochs) {
        finish(LmOutcome::kImproved);
        return;
      }
      begin_epoch();
      phase_ = Phase::kAccumulate;
      return;
    }
    net_->params() = w0_;
    mu_ *= static_cast<S>(cfg_.mu_inc);
    if (mu_ > static_cast<S>(cfg_.mu_max)) {
      finish(stats_.epochs > 0 ? LmOutcome::kImproved : LmOutcome::kMuLimit);
      return;
    }
    phase_ = Phase::kSolve;  // same J'J, larger mu
  }

  void finish(LmOutcome o) noexcept {
    stats_.last = o;
    phase_ = Phase::kDone;
  }

  Net* net_ = nullptr;
  const SampleT* data_ = nullptr;
  int n_ = 0;
  int row_ = 0;
  LmConfig cfg_{};
  S mu_ = 0;
  S sse_ = 0;
  S trial_sse_ = 0;
  Phase phase_ = Phase::kIdle;
  Stats stats_{};
  Eigen::Matrix<S, P, P> H_;  ///< J'J, lower triangle (its diagonal carries + mu while solving)
  Eigen::Matrix<S, P, 1> diag_;
  bool diag_stale_ = true;
  Eigen::LDLT<Eigen::Matrix<S, P, P>> ldlt_;
  Eigen::Matrix<S, P, 1> g_;
  Eigen::Matrix<S, R, P> Jc_;
  Eigen::Matrix<S, R, 1> ec_;
  // Fine cut: D of the LDL' factor, L(j, k) D(k) of the column in work.
  bool fine_ = false;
  bool defer_end_ = false;  ///< packing: the end of a pass (accumulate, trial) is a unit of its own
  int acc_rows_ = R;
  int trial_rows_ = R;
  long factor_macs_ = 0;
  int col_ = 0;
  bool mirrored_ = false;
  bool solve_started_ = false;
  typename Net::Params d_;
  typename Net::Params v_;
  typename Net::Params dw_;
  typename Net::Params w0_;
};

}  // namespace windhover::nn
