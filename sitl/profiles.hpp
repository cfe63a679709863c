// The names of the disturbance profiles a scenario selects: payload (34)/(35) and the profiles
// of the scenario files; wind (36)-(44) and its gusts and breakpoints. Header-only, so a program
// that only names a scenario (windhover-fc takes the same flags as the plant) does not link the
// plant.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::sitl {

enum class PayloadProfile : std::uint8_t { kNone, kStep, kSine, kRamp, kDrop, kBreakpoints };
enum class WindProfile : std::uint8_t { kNone, kStep, kSine, kGusts, kBreakpoints };

namespace detail {
inline constexpr std::string_view kPayloadNames[] = {"none", "step", "sine",
                                                     "ramp", "drop", "breakpoints"};
inline constexpr std::string_view kWindNames[] = {"none", "step", "sine", "gusts", "breakpoints"};
}  // namespace detail

constexpr std::string_view name(PayloadProfile p) noexcept {
  const auto i = static_cast<std::size_t>(p);
  return i < std::size(detail::kPayloadNames) ? detail::kPayloadNames[i] : "unknown";
}
constexpr std::string_view name(WindProfile w) noexcept {
  const auto i = static_cast<std::size_t>(w);
  return i < std::size(detail::kWindNames) ? detail::kWindNames[i] : "unknown";
}

constexpr std::optional<PayloadProfile> payload_from_name(std::string_view n) noexcept {
  for (std::size_t i = 0; i < std::size(detail::kPayloadNames); ++i) {
    if (detail::kPayloadNames[i] == n) return static_cast<PayloadProfile>(i);
  }
  return std::nullopt;
}
constexpr std::optional<WindProfile> wind_from_name(std::string_view n) noexcept {
  for (std::size_t i = 0; i < std::size(detail::kWindNames); ++i) {
    if (detail::kWindNames[i] == n) return static_cast<WindProfile>(i);
  }
  return std::nullopt;
}

}  // namespace windhover::sitl
