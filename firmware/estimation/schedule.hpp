// How the neural estimators' learning is cut into each control period's work (the schedules)
// and their names. Light: no estimator, no Eigen, so that configurations and command lines can
// name a schedule.
//
// period (the default): the offline training is cut fine (4-row accumulate units, 10-row trial
//   units, a resumable LDL' in 10 000 multiply-add units) and packed into a budget of
//   2 300 000 counted Cortex-M7 instructions per period together with the online learning,
//   whose mu trials are bounded to 9 per period in all. The period's whole work stays under
//   half of Ts at 480 MHz (docs/timing.md, "The period schedule").
// coarse: the paper-sized units: 4 whole-batch units per period, the factorisation in one
//   (Eigen's LDLT), no shared trial bound. Its worst period exceeds Ts on the Cortex-M7 image
//   (docs/timing.md); it stays selectable for comparison with the tables of earlier releases.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "firmware/nn/lm_config.hpp"

namespace windhover::estimation {

enum class Schedule : std::uint8_t { kPeriod, kCoarse };

struct ScheduleInfo {
  Schedule schedule;
  std::string_view name;
  std::string_view summary;  ///< one phrase for help texts
  nn::BatchSchedule batch;   ///< BankConfig::batch_schedule
  int units_per_tick;        ///< BankConfig::batch_units_per_tick (without packing)
  int online_trials_per_tick;  ///< BankConfig::online_trials_per_tick (0: no shared bound)
};

/// The period budget of the default schedule, in counted Cortex-M7 instructions
/// (estimation::WorkCosts): 2 300 000 of the 2 400 000 that are half of Ts at 480 MHz.
inline constexpr long kPeriodTickBudget = 2'300'000;

/// The registry of schedules, the default first: every name --schedule and the scenario files
/// accept, and the help text's description, come from here.
inline constexpr std::array<ScheduleInfo, 2> kSchedules{{
    {Schedule::kPeriod, "period",
     "the training cut fine and packed into a 2 300 000-instruction period budget (the default)",
     nn::BatchSchedule{4, 10, 10'000, kPeriodTickBudget}, 4, 9},
    {Schedule::kCoarse, "coarse",
     "4 whole-batch training units per period, the factorisation in one (overruns Ts on the Cortex-M7)",
     nn::BatchSchedule{}, 4, 0},
}};

inline constexpr std::array<std::string_view, kSchedules.size()> kScheduleNames = [] {
  std::array<std::string_view, kSchedules.size()> names{};
  for (std::size_t i = 0; i < kSchedules.size(); ++i) names[i] = kSchedules[i].name;
  return names;
}();

constexpr const ScheduleInfo& schedule_info(Schedule s) noexcept {
  for (const ScheduleInfo& i : kSchedules) {
    if (i.schedule == s) return i;
  }
  return kSchedules[0];
}
constexpr std::string_view name(Schedule s) noexcept { return schedule_info(s).name; }
constexpr std::optional<Schedule> schedule_from_name(std::string_view n) noexcept {
  for (const ScheduleInfo& i : kSchedules) {
    if (i.name == n) return i.schedule;
  }
  return std::nullopt;
}

/// The default schedule (kSchedules' first entry).
inline constexpr const ScheduleInfo& kDefaultSchedule = kSchedules[0];

}  // namespace windhover::estimation
