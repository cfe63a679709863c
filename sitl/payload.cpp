#include "sitl/payload.hpp"

#include <cmath>

namespace windhover::sitl {

std::string_view name(PayloadProfile p) noexcept {
  switch (p) {
    case PayloadProfile::kNone: return "none";
    case PayloadProfile::kStep: return "step";
    case PayloadProfile::kSine: return "sine";
  }
  return "unknown";
}

std::optional<PayloadProfile> payload_from_name(std::string_view n) noexcept {
  if (n == "none") return PayloadProfile::kNone;
  if (n == "step") return PayloadProfile::kStep;
  if (n == "sine") return PayloadProfile::kSine;
  return std::nullopt;
}

double total_mass_kg(PayloadProfile p, double m, double t) noexcept {
  if (p == PayloadProfile::kNone || t < kPayloadOnset_s) return m;
  if (p == PayloadProfile::kStep) return 3.0 * m;
  constexpr double kTwoPi = 6.283185307179586;
  return 2.0 * m + m * std::sin(kTwoPi / 8.0 * t);
}

}  // namespace windhover::sitl
