// Where the controller's estimates come from (the estimator slot's modes) and their names.
// Light: no estimator, no Eigen, so that configurations and command lines can name a mode.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::estimation {

/// nominal (the model mass, no disturbance), neuro (the three adaptive neural estimators), oracle
/// (the SITL truth), dob and rls (the classic baselines); estimator_slot.hpp says more.
enum class Mode : std::uint8_t { kNominal, kNeuro, kOracle, kDob, kRls };

/// Every mode's name, in the order the tables list them (what --estimator accepts).
inline constexpr std::array<std::string_view, 5> kModeNames = {"nominal", "neuro", "dob", "rls",
                                                               "oracle"};

std::string_view name(Mode mode) noexcept;
std::optional<Mode> mode_from_name(std::string_view name) noexcept;

}  // namespace windhover::estimation
