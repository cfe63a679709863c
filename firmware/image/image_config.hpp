// The flight image's configuration, passed by the host on QEMU's semihosting command line
// (start-up only): space-separated key=value tokens after the program name.
//
//   trajectory=<name>   estimator=<nominal|neuro|dob|rls|oracle>   seed=<decimal>
//   reversible=<0|1>   mass_handover=<0|1>
//   schedule=<period|coarse>                    the learning's schedule (estimation/schedule.hpp)
//   batch_units= batch_rows= batch_trial_rows= batch_factor_macs= batch_tick_budget=
//   online_trials=     decimal: the schedule's fields one by one (after schedule=, they override it)
//   mass= arm= drag= thrust= ixx= iyy= izz= omega_max=   16 hex digits: the IEEE-754 bits of
//                                                        the double (exact, no float parsing)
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

/// Applies every token after the first (the program name). On an error, bad_token is the
/// offending token and the function returns its status (earlier tokens stay applied).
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

}  // namespace windhover::board
