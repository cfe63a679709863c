// What the estimator bank's scheduler (EstimatorBank, packing: nn::BatchSchedule::tick_budget)
// weighs the learning work in: Cortex-M7 instructions, measured on the timing image
// (windhover-wcet --target cortex-m7) and rounded up (docs/timing.md, "Packing the units"). The
// work is counted (rows, multiply-adds, online mu trials), never timed, so a tick's schedule is
// the same on every machine; a new target would measure its own weights.
#pragma once

#include "firmware/nn/lm_config.hpp"

namespace windhover::estimation {

struct WorkCosts {
  /// The batch trainer's units (nn::BatchTrainer::next_unit_cost): per accumulate row, end of
  /// the accumulate pass, per trial row, end of the trial, per multiply-add of the LDL'.
  nn::UnitCosts batch{31'000, 190'000, 2'800, 55'000, 7};
  long mass_online = 28'500;     ///< the mass network's online iteration, before its trials
  long mass_trial = 16'600;      ///< per mu trial of the mass network (window 4)
  long dist_online = 63'500;     ///< a wind network's online iteration, before its trials
  long dist_trial = 43'500;      ///< per mu trial of a wind network (window 8)
  long tick_rest = 25'000;       ///< the rest of a tick: decode, forward passes, control, encode
  long batch_start = 55'000;     ///< a training's start in this tick (J'J cleared, the first epoch set up)
};

}  // namespace windhover::estimation
