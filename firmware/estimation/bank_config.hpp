// The neural estimators' configuration (the bank of estimator_bank.hpp): bounds, training
// schedule, LM settings. Light: no network, no Eigen, so that the flight configuration can hold it.
#pragma once

#include <cstdint>

#include "firmware/control/vehicle.hpp"
#include "firmware/estimation/bootstrap.hpp"
#include "firmware/estimation/parameter_models.hpp"
#include "firmware/estimation/schedule.hpp"
#include "firmware/estimation/work_costs.hpp"
#include "firmware/math/real.hpp"
#include "firmware/nn/lm_config.hpp"

namespace windhover::estimation {

/// The bank's sizes (the networks, their windows, the offline data set): compile-time, so that
/// every workspace is a fixed-size member.
inline constexpr int kHiddenUnits = 20;   ///< the paper's hidden layer
inline constexpr int kNetInputs = 4;
inline constexpr int kMassWindow = 4;     ///< online window of the mass estimator [samples]
inline constexpr int kDistWindow = 8;     ///< online window of the wind estimators [samples]
inline constexpr int kOfflineSamples = 200;  ///< 2 s at Ts = 10 ms
inline constexpr int kBatchRowsPerUnit = 50;

struct BankConfig {
  /// The vehicle the firmware believes it flies: the nominal mass, the thrust coefficient and
  /// the mass bounds come from it (and g from control::kGravity_mps2), nowhere else.
  control::VehicleParams vehicle{};
  Real mass_min_factor = Real(0.5);   ///< estimate bounds: half the vehicle's mass ...
  Real mass_max_factor = Real(4.0);   ///< ... to four times it (payload capacity)
  Real mass_step_factor = Real(1.0);  ///< rate limit per tick, in vehicle masses
  Real dist_max_mps2 = Real(40.0);    ///< |dist| bound
  Real dist_step_mps2 = Real(10.0);   ///< rate limit per tick
  int collect_ticks = 200;
  int batch_units_per_tick = kDefaultSchedule.units_per_tick;
  /// How the offline training's work is cut (nn::BatchSchedule) and how many online mu trials
  /// one tick may make in all (mass, then X, then Y; each network at least one; 0: no shared
  /// bound, each network up to lm.max_trials). The default: the period schedule
  /// (schedule.hpp); docs/timing.md measures what each schedule does to the worst tick.
  nn::BatchSchedule batch_schedule = kDefaultSchedule.batch;
  WorkCosts work_costs{};  ///< packing: what the scheduler weighs the units and trials in
  int online_trials_per_tick = kDefaultSchedule.online_trials_per_tick;
  nn::LmConfig lm{};
  std::uint64_t seed = 1;
  /// What supplies the estimates while a network collects and trains (bootstrap.hpp), and the
  /// blend into a trained network's estimate [ticks; 0: at once]. The estimator slot uses them
  /// (estimator_slot.hpp); the bank itself does not.
  Bootstrap bootstrap = kDefaultBootstrap;
  int bootstrap_blend_ticks = kDefaultBootstrapBlendTicks;

  [[nodiscard]] Real nominal_mass_kg() const noexcept { return vehicle.mass_kg; }
  [[nodiscard]] Real mass_min_kg() const noexcept { return mass_min_factor * vehicle.mass_kg; }
  [[nodiscard]] Real mass_max_kg() const noexcept { return mass_max_factor * vehicle.mass_kg; }
  [[nodiscard]] Real mass_step_kg() const noexcept { return mass_step_factor * vehicle.mass_kg; }
};

/// Sets the schedule's cut, units per tick and trial bound (schedule.hpp).
constexpr void apply_schedule(BankConfig& b, Schedule s) noexcept {
  const ScheduleInfo& i = schedule_info(s);
  b.batch_schedule = i.batch;
  b.batch_units_per_tick = i.units_per_tick;
  b.online_trials_per_tick = i.online_trials_per_tick;
}

/// The parameter models' limits for a bank configuration (the bank and the baselines use them;
/// defined with the bank, estimator_bank.cpp).
ModelLimits model_limits(const BankConfig& cfg) noexcept;

}  // namespace windhover::estimation
