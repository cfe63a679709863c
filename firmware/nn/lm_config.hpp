// What the Levenberg-Marquardt trainers share: settings, outcomes, the batch trainer's work
// schedule and unit weights (the trainers: window_trainer.hpp, batch_trainer.hpp). Light: no
// Eigen, so that configurations can hold them.
#pragma once

#include <cstdint>

#include "firmware/math/real.hpp"

namespace windhover::nn {

struct LmConfig {
  Real mu_init = Real(1e-3);
  Real mu_dec = Real(0.1);
  Real mu_inc = Real(10.0);
  Real mu_max = Real(1e10);
  int max_trials = 4;         ///< window trainer: mu increases tried per iteration (work bound)
  int max_epochs = 15;        ///< batch trainer
  Real min_gradient = Real(1e-7); ///< batch trainer: stop when |J'e| falls below (trainlm default)
};

enum class LmOutcome : std::uint8_t {
  kImproved,       ///< a step lowered the error and was taken
  kNoImprovement,  ///< no trial within the work bound lowered it; weights unchanged
  kMuLimit,        ///< mu exceeded mu_max: the error surface gives no descent (diverged)
  kNonFinite,      ///< a non-finite error or step: weights unchanged
};

/// How the batch trainer cuts its work into units (each unit bounded; work(1) does one).
/// The default (all 0) is the coarse cut: R rows per accumulate or trial unit (a blocked
/// rank-R update of J'J) and the whole factorisation and solve (Eigen's LDLT) as one unit.
/// The fine cut (any field > 0) goes row by row and factors with a resumable LDL' in column
/// blocks; its sums run in a fixed order that does not depend on the cut, so every fine cut
/// gives the same weights (they differ from the coarse cut's in the last digits: another
/// summation order and factorisation). docs/timing.md measures both.
///
/// Packing (tick_budget > 0, fine cut): instead of a fixed number of units per tick, the
/// scheduler (estimation::EstimatorBank) runs units while their counted cost fits what the tick
/// has left of tick_budget after its online learning. Costs are counted from the work itself
/// (rows, multiply-adds of the factorisation, online mu trials), never from a clock, so a
/// tick's schedule is the same on every machine; the trainer counts its units' work
/// (BatchTrainer::next_unit_cost with the weights of UnitCosts), the scheduler weighs it
/// (estimation::WorkCosts: Cortex-M7 instructions).
struct BatchSchedule {
  int accumulate_rows = 0;  ///< rows per accumulate unit (1..R); 0: R, blocked
  int trial_rows = 0;       ///< rows per trial unit (1..R); 0: R
  int factor_macs = 0;      ///< multiply-adds per factorisation unit; 0: one unit (Eigen LDLT)
  long tick_budget = 0;     ///< packing: the tick's cost budget (the scheduler's units); 0: off
  [[nodiscard]] bool fine() const noexcept {
    return accumulate_rows > 0 || trial_rows > 0 || factor_macs > 0 || tick_budget > 0;
  }
};

/// What the batch trainer's units weigh, in the scheduler's cost units (the scheduler gives
/// the numbers: estimation::WorkCosts).
struct UnitCosts {
  long accumulate_row = 0;  ///< one row of J'J, J'e (forward pass with gradient, P(P+1)/2 MACs)
  long accumulate_end = 0;  ///< end of the pass: finiteness of J'J, gradient norm
  long trial_row = 0;       ///< one row of the trial error (a forward pass)
  long trial_end = 0;       ///< end of the trial: accept (clear J'J) or restore
  long factor_mac = 0;      ///< per counted multiply-add of the LDL' and its substitutions
};

}  // namespace windhover::nn
