// What covers the neural estimators' collection phase (the bootstraps) and their names. Light:
// no estimator, no Eigen, so that configurations and command lines can name a bootstrap.
//
// While a network collects its 2 s of data and trains (Pseudocode 1), it has no estimate of its
// own. none: the paper's rule, the nominal value (the believed mass, no disturbance) stands in.
// rls / dob: the classic estimator of that name (rls_estimator.hpp, disturbance_observer.hpp)
// runs from the first period and supplies the mass and the X/Y disturbances; when a network has
// trained, its estimate takes over by a linear blend over BankConfig::bootstrap_blend_ticks
// (the classic one keeps running and takes the channel back, the same way, after a network's
// protection reset). estimator_slot.hpp does the blend; docs/estimators.md, "Bootstrap".
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

namespace windhover::estimation {

enum class Bootstrap : std::uint8_t { kNone, kRls, kDob };

struct BootstrapInfo {
  Bootstrap bootstrap;
  std::string_view name;
  std::string_view summary;  ///< one phrase for help texts
};

/// The registry of bootstraps: every name --bootstrap, the scenario files, the image's command
/// line and the trace header accept, and the help text's description, come from here.
inline constexpr std::array<BootstrapInfo, 3> kBootstraps{{
    {Bootstrap::kNone, "none", "the nominal values until a network is trained (the paper's rule)"},
    {Bootstrap::kRls, "rls", "recursive least squares from the first period, blended into the trained networks"},
    {Bootstrap::kDob, "dob", "the disturbance observer from the first period, blended into the trained networks"},
}};

inline constexpr std::array<std::string_view, kBootstraps.size()> kBootstrapNames = [] {
  std::array<std::string_view, kBootstraps.size()> names{};
  for (std::size_t i = 0; i < kBootstraps.size(); ++i) names[i] = kBootstraps[i].name;
  return names;
}();

constexpr std::string_view name(Bootstrap b) noexcept {
  for (const BootstrapInfo& i : kBootstraps) {
    if (i.bootstrap == b) return i.name;
  }
  return "unknown";
}
constexpr std::optional<Bootstrap> bootstrap_from_name(std::string_view n) noexcept {
  for (const BootstrapInfo& i : kBootstraps) {
    if (i.name == n) return i.bootstrap;
  }
  return std::nullopt;
}

/// The default: rls (docs/estimators.md, "Bootstrap", has the measurements it rests on).
inline constexpr Bootstrap kDefaultBootstrap = Bootstrap::kRls;
/// The blend from the bootstrap's estimate to a trained network's: 50 periods (0.5 s at Ts).
inline constexpr int kDefaultBootstrapBlendTicks = 50;

}  // namespace windhover::estimation
