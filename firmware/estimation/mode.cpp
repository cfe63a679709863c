#include "firmware/estimation/mode.hpp"

namespace windhover::estimation {

std::string_view name(Mode mode) noexcept {
  for (const ModeInfo& m : kModes) {
    if (m.mode == mode) return m.name;
  }
  return "unknown";
}

std::optional<Mode> mode_from_name(std::string_view n) noexcept {
  for (const ModeInfo& m : kModes) {
    if (m.name == n) return m.mode;
  }
  return std::nullopt;
}

}  // namespace windhover::estimation
