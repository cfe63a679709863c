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
      : mode_(mode), nominal_{bank.nominal_mass_kg(), Real(0.0), Real(0.0)}, bank_(bank) {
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
      return {b.mass_kg, b.dist_x_mps2, b.dist_y_mps2, b.mass_ready};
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
  [[nodiscard]] std::uint32_t oracle_fallbacks() const noexcept { return oracle_fallbacks_; }
  /// The neural estimators (used in neuro mode only).
  [[nodiscard]] const EstimatorBank& bank() const noexcept { return bank_; }
  [[nodiscard]] EstimatorBank& bank() noexcept { return bank_; }
  /// The classic baselines (used in dob and rls mode only).
  [[nodiscard]] const DisturbanceObserver& dob() const noexcept { return dob_; }
  [[nodiscard]] const RlsEstimator& rls() const noexcept { return rls_; }
  /// The counters of the active baseline (zero in the other modes).
  [[nodiscard]] BaselineCounters baseline_counters() const noexcept {
    if (mode_ == Mode::kDob) return dob_.counters();
    if (mode_ == Mode::kRls) return rls_.counters();
    return BaselineCounters{};
  }

 private:
  static Estimates from(const BaselineEstimates& b) noexcept {
    return {b.mass_kg, b.dist_x_mps2, b.dist_y_mps2};
  }

  Mode mode_;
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
