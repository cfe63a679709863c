// Payload (mass disturbance) profiles: the paper's (34) step and (35) sine, and user profiles
// (ramp, drop, breakpoints) for scenario files.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "sitl/profiles.hpp"

namespace windhover::sitl {

/// Payload onset [s] for both profiles (paper, section 4.2).
inline constexpr double kPayloadOnset_s = 4.0;
inline constexpr std::size_t kMaxMassBreakpoints = 32;

struct MassBreakpoint {
  double t_s = 0.0;
  double added_kg = 0.0;
};

/// A payload profile and its numbers. The defaults are the paper's: the added mass is
/// `added_ratio` times the vehicle's mass unless `added_kg` is set (finite).
struct PayloadParams {
  PayloadProfile profile = PayloadProfile::kNone;
  double onset_s = kPayloadOnset_s;  ///< step, sine, ramp start
  double added_ratio = 2.0;          ///< step / ramp / drop: added mass = ratio * m
  double added_kg = NAN;             ///< overrides added_ratio when finite
  double sine_mean_ratio = 1.0;      ///< sine: added = m (mean + amplitude sin(2 pi t / period))
  double sine_amplitude_ratio = 1.0;
  double sine_period_s = 8.0;
  double ramp_s = 4.0;               ///< ramp: from 0 to the added mass over this time
  double drop_s = 4.0;               ///< drop: the added mass is carried from t = 0 until drop_s
  std::uint8_t breakpoint_count = 0; ///< breakpoints: added mass, linear between, held outside
  std::array<MassBreakpoint, kMaxMassBreakpoints> breakpoints{};

  constexpr PayloadParams() noexcept = default;
  // NOLINTNEXTLINE(google-explicit-constructor): a profile with the paper's numbers
  constexpr PayloadParams(PayloadProfile p) noexcept : profile(p) {}
};

inline std::string_view name(const PayloadParams& p) noexcept { return name(p.profile); }

/// Total mass m + dist_m [kg] at time t for vehicle mass m:
///  none: m;  step (34): m + 2m step(t - 4);  sine (35): m before 4 s, 2m + m sin(2 pi t / 8) after.
double total_mass_kg(PayloadProfile p, double vehicle_mass_kg, double t_s) noexcept;
/// The same for any profile and its parameters (never below 0).
double total_mass_kg(const PayloadParams& p, double vehicle_mass_kg, double t_s) noexcept;

}  // namespace windhover::sitl
