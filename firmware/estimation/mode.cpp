#include "firmware/estimation/mode.hpp"

namespace windhover::estimation {

std::string_view name(Mode mode) noexcept {
  switch (mode) {
    case Mode::kNominal: return "nominal";
    case Mode::kNeuro: return "neuro";
    case Mode::kOracle: return "oracle";
    case Mode::kDob: return "dob";
    case Mode::kRls: return "rls";
  }
  return "unknown";
}

std::optional<Mode> mode_from_name(std::string_view n) noexcept {
  if (n == "nominal") return Mode::kNominal;
  if (n == "neuro") return Mode::kNeuro;
  if (n == "oracle") return Mode::kOracle;
  if (n == "dob") return Mode::kDob;
  if (n == "rls") return Mode::kRls;
  return std::nullopt;
}

}  // namespace windhover::estimation
