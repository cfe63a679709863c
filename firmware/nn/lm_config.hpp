// The Levenberg-Marquardt trainers' settings, outcomes and work schedule (firmware/nn/lm.hpp
// has the trainers). Light: no Eigen, so that configurations can hold them.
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
/// Packing (tick_budget > 0, fine cut): instead of a fixed number of units per tick, the bank
/// runs units while their counted cost fits what the tick has left of tick_budget after its
/// online learning. Costs are counted from the work itself (rows, multiply-adds of the
/// factorisation, online mu trials), never from a clock, so a tick's schedule is the same on
/// every machine. WorkCosts weighs them in Cortex-M7 instructions, measured on the timing image
/// and rounded up (docs/timing.md, "Packing the units"); a new target would measure its own.
struct WorkCosts {
  long accumulate_row = 31'000;  ///< one row of J'J, J'e (forward pass with gradient, P(P+1)/2 MACs)
  long accumulate_end = 190'000; ///< end of the pass: finiteness of J'J, gradient norm
  long trial_row = 2'800;        ///< one row of the trial error (a forward pass)
  long trial_end = 55'000;       ///< end of the trial: accept (clear J'J) or restore
  long factor_mac = 7;           ///< per counted multiply-add of the LDL' and its substitutions
  long mass_online = 28'500;     ///< the mass network's online iteration, before its trials
  long mass_trial = 16'600;      ///< per mu trial of the mass network (window 4)
  long dist_online = 63'500;     ///< a wind network's online iteration, before its trials
  long dist_trial = 43'500;      ///< per mu trial of a wind network (window 8)
  long tick_rest = 25'000;       ///< the rest of a tick: decode, forward passes, control, encode
  long batch_start = 55'000;     ///< a training's start in this tick (J'J cleared, the first epoch set up)
};

struct BatchSchedule {
  int accumulate_rows = 0;  ///< rows per accumulate unit (1..R); 0: R, blocked
  int trial_rows = 0;       ///< rows per trial unit (1..R); 0: R
  int factor_macs = 0;      ///< multiply-adds per factorisation unit; 0: one unit (Eigen LDLT)
  long tick_budget = 0;     ///< packing: the tick's cost budget (WorkCosts units); 0: off
  WorkCosts costs{};
  [[nodiscard]] bool fine() const noexcept {
    return accumulate_rows > 0 || trial_rows > 0 || factor_macs > 0 || tick_budget > 0;
  }
};

}  // namespace windhover::nn
