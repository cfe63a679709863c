// The estimator slot: where the controller gets m_est, distX_est, distY_est from.
//
// Modes: nominal (the model mass, no disturbance: the paper's "PID" columns), neuro (the three
// adaptive neural estimators: the paper's "Neuro" columns), the classic baselines dob (a
// disturbance observer per axis) and rls (recursive least squares with forgetting) on the same
// parameter models, and oracle (the true values from the SITL harness: the floor the
// estimators are measured against).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "firmware/estimation/bootstrap.hpp"
#include "firmware/estimation/disturbance_observer.hpp"
#include "firmware/estimation/estimates.hpp"
#include "firmware/estimation/estimator_bank.hpp"
#include "firmware/estimation/mode.hpp"
#include "firmware/estimation/parameter_models.hpp"
#include "firmware/estimation/rls_estimator.hpp"

namespace windhover::estimation {

class EstimatorSlot {
 public:
  /// baselines: the settings of the dob and rls modes (the flight task derives them by their
  /// rules; docs/estimators.md).
  EstimatorSlot(Mode mode, const BankConfig& bank, const DobConfig& dob = DobConfig{},
                const RlsConfig& rls = RlsConfig{}) noexcept
      : mode_(mode),
        bootstrap_(mode == Mode::kNeuro ? bank.bootstrap : Bootstrap::kNone),
        blend_ticks_(bank.bootstrap_blend_ticks > 0 ? bank.bootstrap_blend_ticks : 1),
        nominal_{bank.nominal_mass_kg(), Real(0.0), Real(0.0)},
        bank_(bank) {
    dob_.configure(bank, dob);
    rls_.configure(bank, rls);
  }

  /// Oracle input; ignored in nominal mode.
  void set_truth(const Truth& truth) noexcept {
    truth_ = truth;
    have_truth_ = true;
  }

  /// The estimates for this control sample. period: the data of the period that just ended,
  /// null when there is none (first sample, or the last tick sent no command); the neural
  /// estimators learn from it and hold their estimates without it. An oracle without truth
  /// (frames missing) falls back to nominal and counts it.
  Estimates current(const PeriodData* period) noexcept {
    const Estimates e = estimate(period);
    learn();
    return e;
  }

  /// current() in two halves: estimate() gives this sample's estimates (the control side) and
  /// keeps the period's learning job, learn() then teaches the neural estimators the period
  /// (the flight task calls it after the rotor command is sent, or hands take_job() to its
  /// learning part). The baselines learn inside estimate(): their update is a few hundred
  /// instructions.
  Estimates estimate(const PeriodData* period) noexcept {
    if (mode_ == Mode::kNominal) return nominal_;
    if (mode_ == Mode::kNeuro) {
      // No learning here, not even of a job nobody took (it is replaced): the control part
      // never reaches the learning (the image's stack report walks it from the SysTick).
      const BankEstimates b = period != nullptr ? bank_.estimate(*period, job_) : bank_.hold(job_);
      if (bootstrap_ == Bootstrap::kNone) {
        return {b.mass_kg, b.dist_x_mps2, b.dist_y_mps2, b.mass_ready, b.mass_ready ? Real(1.0) : Real(0.0)};
      }
      return bootstrapped(b, bootstrap_ == Bootstrap::kRls
                                 ? (period != nullptr ? rls_.step(*period) : rls_.hold())
                                 : (period != nullptr ? dob_.step(*period) : dob_.hold()));
    }
    if (mode_ == Mode::kDob) return from(period != nullptr ? dob_.step(*period) : dob_.hold());
    if (mode_ == Mode::kRls) return from(period != nullptr ? rls_.step(*period) : rls_.hold());
    if (!have_truth_) {
      ++oracle_fallbacks_;
      return nominal_;
    }
    return {truth_.mass_kg, truth_.dist_x_mps2, truth_.dist_y_mps2};
  }

  /// offline_on_hold: a tick without period data still advances an offline training under
  /// way (false: it does not, e.g. while the failsafe has stopped the learning).
  void learn(bool offline_on_hold = true) noexcept { learn(take_job(), offline_on_hold); }

  /// The control part's hand-off: the learning job the last estimate() kept (kind kNone if
  /// none), which is then cleared.
  LearningJob take_job() noexcept {
    const LearningJob j = job_;
    job_.kind = LearningJob::Kind::kNone;
    return j;
  }
  /// take_job() into out, copying the period's data only when there is a job.
  void take_job(LearningJob& out) noexcept {
    if (job_.kind == LearningJob::Kind::kNone) {
      out.kind = LearningJob::Kind::kNone;
      return;
    }
    out = job_;
    job_.kind = LearningJob::Kind::kNone;
  }
  /// The learning part: the neural estimators learn one job (estimator_bank.hpp).
  void learn(const LearningJob& job, bool offline_on_hold) noexcept {
    if (mode_ == Mode::kNeuro) bank_.learn(job, offline_on_hold);
  }

  [[nodiscard]] Mode mode() const noexcept { return mode_; }
  /// neuro: what covers the networks' collection (none in the other modes).
  [[nodiscard]] Bootstrap bootstrap() const noexcept { return bootstrap_; }
  /// neuro with a bootstrap: each network's share of its estimate (mass, X, Y), 0 .. 1.
  [[nodiscard]] const std::array<Real, 3>& network_share() const noexcept { return share_; }
  [[nodiscard]] std::uint32_t oracle_fallbacks() const noexcept { return oracle_fallbacks_; }
  /// The neural estimators (used in neuro mode only).
  [[nodiscard]] const EstimatorBank& bank() const noexcept { return bank_; }
  [[nodiscard]] EstimatorBank& bank() noexcept { return bank_; }
  /// The classic baselines (used in dob and rls mode only).
  [[nodiscard]] const DisturbanceObserver& dob() const noexcept { return dob_; }
  [[nodiscard]] const RlsEstimator& rls() const noexcept { return rls_; }
  /// The counters of the active baseline (zero in the other modes; neuro: its bootstrap's).
  [[nodiscard]] BaselineCounters baseline_counters() const noexcept {
    if (mode_ == Mode::kDob || (mode_ == Mode::kNeuro && bootstrap_ == Bootstrap::kDob)) return dob_.counters();
    if (mode_ == Mode::kRls || (mode_ == Mode::kNeuro && bootstrap_ == Bootstrap::kRls)) return rls_.counters();
    return BaselineCounters{};
  }

 private:
  static Estimates from(const BaselineEstimates& b) noexcept {
    return {b.mass_kg, b.dist_x_mps2, b.dist_y_mps2};
  }

  /// The bootstrap's blend (bootstrap.hpp): each channel counts its blend ticks up (to
  /// blend_ticks_) while its network is ready and down (to 0) while it is not, one per control
  /// sample; its network share is w = count / blend_ticks_ and the estimate the classic one plus
  /// w times the difference. The classic estimate adapts from the first period, so the mass is
  /// never the nominal value's stand-in: mass_learned from the first sample, and the Z
  /// integrator needs no hand-over (the blend is continuous). A network ready at the first
  /// sample (weights from a host tool) gives the estimate from the start: nothing to blend from.
  Estimates bootstrapped(const BankEstimates& net, const BaselineEstimates& classic) noexcept {
    const bool ready[3] = {net.mass_ready, net.dist_x_ready, net.dist_y_ready};
    const Real n[3] = {net.mass_kg, net.dist_x_mps2, net.dist_y_mps2};
    const Real c[3] = {classic.mass_kg, classic.dist_x_mps2, classic.dist_y_mps2};
    Real out[3] = {};
    for (std::size_t i = 0; i < 3; ++i) {
      int& t = blend_[i];
      if (!blend_started_) {
        const bool loaded = i == 0 ? bank_.mass().ready() : (i == 1 ? bank_.dist_x().ready() : bank_.dist_y().ready());
        t = loaded ? blend_ticks_ : 0;
      } else {
        t = ready[i] ? (t < blend_ticks_ ? t + 1 : t) : (t > 0 ? t - 1 : t);
      }
      share_[i] = static_cast<Real>(t) / static_cast<Real>(blend_ticks_);
      // Exact at both ends: the classic estimate alone at 0, the network's alone at 1.
      out[i] = t == blend_ticks_ ? n[i] : (t == 0 ? c[i] : c[i] + share_[i] * (n[i] - c[i]));
    }
    blend_started_ = true;
    bank_.follow(out[0], out[1], out[2]);
    return {out[0], out[1], out[2], true, share_[0]};
  }

  Mode mode_;
  Bootstrap bootstrap_;
  int blend_ticks_;                 ///< samples from the classic estimate to a network's (>= 1)
  std::array<int, 3> blend_{};      ///< each channel's blend count, 0 .. blend_ticks_ (mass, X, Y)
  std::array<Real, 3> share_{};     ///< the networks' shares, blend_ / blend_ticks_
  bool blend_started_ = false;      ///< a bootstrapped estimate has been given
  Estimates nominal_;
  EstimatorBank bank_;
  DisturbanceObserver dob_{};
  RlsEstimator rls_{};
  LearningJob job_{};  ///< estimate()'s job, until take_job() or learn()
  Truth truth_{};
  bool have_truth_ = false;
  std::uint32_t oracle_fallbacks_ = 0;
};

}  // namespace windhover::estimation
