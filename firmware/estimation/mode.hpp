// Where the controller's estimates come from (the estimator slot's modes) and their names.
// Light: no estimator, no Eigen, so that configurations and command lines can name a mode.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::estimation {

/// nominal (the model mass, no disturbance), neuro (the three adaptive neural estimators), oracle
/// (the SITL truth), dob and rls (the classic baselines); estimator_slot.hpp says more.
enum class Mode : std::uint8_t { kNominal, kNeuro, kOracle, kDob, kRls };

/// The registry of modes, in the order the tables list them: every name --estimator, the
/// campaign and the scenario files accept, and the help text's description, come from here.
struct ModeInfo {
  Mode mode;
  std::string_view name;
  std::string_view summary;  ///< one phrase for help texts
};
inline constexpr std::array<ModeInfo, 5> kModes{{
    {Mode::kNominal, "nominal", "model mass, no disturbance"},
    {Mode::kNeuro, "neuro", "the adaptive neural estimators"},
    {Mode::kDob, "dob", "a disturbance observer per axis"},
    {Mode::kRls, "rls", "recursive least squares with forgetting"},
    {Mode::kOracle, "oracle", "true values from the plant"},
}};

/// Every mode's name, in kModes' order.
inline constexpr std::array<std::string_view, kModes.size()> kModeNames = [] {
  std::array<std::string_view, kModes.size()> names{};
  for (std::size_t i = 0; i < kModes.size(); ++i) names[i] = kModes[i].name;
  return names;
}();

std::string_view name(Mode mode) noexcept;
std::optional<Mode> mode_from_name(std::string_view name) noexcept;

}  // namespace windhover::estimation
