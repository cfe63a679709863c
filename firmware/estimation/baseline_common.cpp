#include "firmware/estimation/baseline_common.hpp"

namespace windhover::estimation {

BaselineLimits baseline_limits(const BankConfig& cfg) noexcept {
  BaselineLimits l;
  l.model = model_limits(cfg);
  l.nominal_mass_kg = cfg.nominal_mass_kg;
  l.mass_min_kg = cfg.mass_min_kg;
  l.mass_max_kg = cfg.mass_max_kg;
  l.mass_step_kg = cfg.mass_step_kg;
  l.dist_max_mps2 = cfg.dist_max_mps2;
  l.dist_step_mps2 = cfg.dist_step_mps2;
  return l;
}

}  // namespace windhover::estimation
