// The names of the disturbance profiles a scenario selects: payload (34)/(35) and the profiles
// of the scenario files; wind (36)-(44) and its gusts and breakpoints. Header-only, so a program
// that only names a scenario (windhover-fc takes the same flags as the plant) does not link the
// plant.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::sitl {

enum class PayloadProfile : std::uint8_t { kNone, kStep, kSine, kRamp, kDrop, kBreakpoints };
enum class WindProfile : std::uint8_t { kNone, kStep, kSine, kGusts, kBreakpoints };

/// The registry of profiles: every name a scenario file takes, and whether the command line's
/// --payload / --wind select it (the profiles that need no parameters of their own).
template <class Profile>
struct ProfileName {
  Profile profile;
  std::string_view name;
  bool on_command_line;
};

inline constexpr std::array<ProfileName<PayloadProfile>, 6> kPayloadProfiles{{
    {PayloadProfile::kNone, "none", true},
    {PayloadProfile::kStep, "step", true},    // (34): mass tripled at t = 4 s
    {PayloadProfile::kSine, "sine", true},    // (35)
    {PayloadProfile::kRamp, "ramp", false},
    {PayloadProfile::kDrop, "drop", false},
    {PayloadProfile::kBreakpoints, "breakpoints", false},
}};
inline constexpr std::array<ProfileName<WindProfile>, 5> kWindProfiles{{
    {WindProfile::kNone, "none", true},
    {WindProfile::kStep, "step", true},  // (36)-(43): step at t = 4 s with noise
    {WindProfile::kSine, "sine", true},  // (44)
    {WindProfile::kGusts, "gusts", false},
    {WindProfile::kBreakpoints, "breakpoints", false},
}};

namespace detail {
template <class Profile, std::size_t N>
constexpr std::string_view name_in(const std::array<ProfileName<Profile>, N>& table, Profile p) noexcept {
  for (const ProfileName<Profile>& e : table) {
    if (e.profile == p) return e.name;
  }
  return "unknown";
}
template <class Profile, std::size_t N>
constexpr std::optional<Profile> find_in(const std::array<ProfileName<Profile>, N>& table,
                                         std::string_view n) noexcept {
  for (const ProfileName<Profile>& e : table) {
    if (e.name == n) return e.profile;
  }
  return std::nullopt;
}
}  // namespace detail

constexpr std::string_view name(PayloadProfile p) noexcept { return detail::name_in(kPayloadProfiles, p); }
constexpr std::string_view name(WindProfile w) noexcept { return detail::name_in(kWindProfiles, w); }

constexpr std::optional<PayloadProfile> payload_from_name(std::string_view n) noexcept {
  return detail::find_in(kPayloadProfiles, n);
}
constexpr std::optional<WindProfile> wind_from_name(std::string_view n) noexcept {
  return detail::find_in(kWindProfiles, n);
}

}  // namespace windhover::sitl
