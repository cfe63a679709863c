// Payload (mass disturbance) profiles: (34) step and (35) sine.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::sitl {

enum class PayloadProfile : std::uint8_t { kNone, kStep, kSine };

std::string_view name(PayloadProfile p) noexcept;
std::optional<PayloadProfile> payload_from_name(std::string_view name) noexcept;

/// Payload onset [s] for both profiles (paper, section 4.2).
inline constexpr double kPayloadOnset_s = 4.0;

/// Total mass m + dist_m [kg] at time t for vehicle mass m:
///  none: m;  step (34): m + 2m step(t - 4);  sine (35): m before 4 s, 2m + m sin(2 pi t / 8) after.
double total_mass_kg(PayloadProfile p, double vehicle_mass_kg, double t_s) noexcept;

}  // namespace windhover::sitl
