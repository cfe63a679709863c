// The flight image's configuration, passed by the host on QEMU's semihosting command line
// (start-up only): space-separated key=value tokens after the program name.
//
//   trajectory=<name>   estimator=<nominal|neuro|dob|rls|oracle>   seed=<decimal>
//   reversible=<0|1>   mass_handover=<0|1>   bootstrap=<none|rls|dob>   (estimation/bootstrap.hpp)
//   schedule=<period|coarse>                    the learning's schedule (estimation/schedule.hpp)
//   batch_units= batch_rows= batch_trial_rows= batch_factor_macs= batch_tick_budget=
//   online_trials=     decimal: the schedule's fields one by one (after schedule=, they override it)
//   mass= arm= drag= thrust= ixx= iyy= izz= omega_max=   16 hex digits: the IEEE-754 bits of
//                                                        the double (exact, no float parsing)
//   nav=<0|1>   nav_horizon=<decimal>                    real sensors through the EKF (NavConfig)
//   nav_pos_x.. nav_att_x.. nav_field_x.. nav_baro_pa= nav_baro_k= nav_pos_sigma=
//   nav_vel_sigma= nav_att_sigma= nav_lat= nav_lon= nav_height=   hex bits as above
//   timer_period_us=<decimal>   the image's own: the timer mode's SysTick period (ImageOptions)
//
// The PIL host writes it from the same flight_config() the SITL runner uses, so both fly the
// same firmware configuration. Pure code (no I/O): the image and the host share it.
#pragma once

#include <cstdint>
#include <string_view>

#include "firmware/app/flight_config.hpp"

namespace windhover::board {

enum class ConfigStatus : std::uint8_t { kOk, kUnknownKey, kBadValue };

/// Applies one key=value token to cfg; cfg is unchanged unless kOk.
ConfigStatus apply_config_token(std::string_view token, app::FlightConfig& cfg) noexcept;

/// The image's own settings, not the flight's.
struct ImageOptions {
  /// timer_period_us=<decimal> (1000..1000000): the timer mode's SysTick period. The flight
  /// still computes with Ts; a longer period is a slowed-down real-time run (windhover-pil
  /// --realtime --time-scale F), for a link that cannot carry a period's frames in 10 ms.
  std::uint32_t timer_period_us = 10'000;
};

/// Applies every token after the first (the program name): timer_period_us= to image, the
/// others to cfg. On an error, bad_token is the offending token and the function returns its
/// status (earlier tokens stay applied).
ConfigStatus apply_command_line(std::string_view line, app::FlightConfig& cfg, ImageOptions& image,
                                std::string_view& bad_token) noexcept;
/// The same for a caller that has no use for the image's own settings.
ConfigStatus apply_command_line(std::string_view line, app::FlightConfig& cfg,
                                std::string_view& bad_token) noexcept;

/// The learning schedule's fields in decimal form: key, field, largest value.
struct ScheduleField {
  enum Field : std::uint8_t { kUnits, kRows, kTrialRows, kFactorMacs, kTickBudget, kOnlineTrials };
  std::string_view key;
  Field field;
  std::uint64_t max;
};
inline constexpr ScheduleField kScheduleFields[] = {
    {"batch_units", ScheduleField::kUnits, 1000},
    {"batch_rows", ScheduleField::kRows, 50},
    {"batch_trial_rows", ScheduleField::kTrialRows, 50},
    {"batch_factor_macs", ScheduleField::kFactorMacs, 10'000'000},
    {"batch_tick_budget", ScheduleField::kTickBudget, 100'000'000},
    {"online_trials", ScheduleField::kOnlineTrials, 100},
};

/// The vehicle fields in hex-bits form: key and member.
struct VehicleField {
  std::string_view key;
  Real control::VehicleParams::*member;
};
inline constexpr VehicleField kVehicleFields[] = {
    {"mass", &control::VehicleParams::mass_kg},
    {"arm", &control::VehicleParams::arm_m},
    {"drag", &control::VehicleParams::drag_coeff_Nms2},
    {"thrust", &control::VehicleParams::thrust_coeff_Ns2},
    {"ixx", &control::VehicleParams::ixx_kgm2},
    {"iyy", &control::VehicleParams::iyy_kgm2},
    {"izz", &control::VehicleParams::izz_kgm2},
    {"omega_max", &control::VehicleParams::omega_max_radps},
};

/// The navigation fields in hex-bits form (app::NavConfig), by slot (a switch, not function
/// pointers: the image's stack analysis resolves no indirect call here).
struct NavField {
  std::string_view key;
  std::uint8_t slot;
};
inline constexpr NavField kNavFields[] = {
    {"nav_pos_x", 0},      {"nav_pos_y", 1},      {"nav_pos_z", 2},       {"nav_att_x", 3},
    {"nav_att_y", 4},      {"nav_att_z", 5},      {"nav_field_x", 6},     {"nav_field_y", 7},
    {"nav_field_z", 8},    {"nav_baro_pa", 9},    {"nav_baro_k", 10},     {"nav_pos_sigma", 11},
    {"nav_vel_sigma", 12}, {"nav_att_sigma", 13}, {"nav_lat", 14},        {"nav_lon", 15},
    {"nav_height", 16},
};
/// The value in a slot (the origin's are doubles, the rest Real) and its setter.
double nav_field(const app::NavConfig& n, std::uint8_t slot) noexcept;
void set_nav_field(app::NavConfig& n, std::uint8_t slot, double v) noexcept;

}  // namespace windhover::board
