// What the classic baseline estimators (disturbance observer, recursive least squares) share:
// their limits, taken from the bank configuration the neural estimators use (the vehicle's
// nominal mass, thrust coefficient and gravity, the same estimate bounds and rate limits), their
// output stage (protection, held ticks) and their counters. docs/estimators.md ("Classic baselines") has the design.
#pragma once

#include <cstdint>

#include "firmware/estimation/bank_config.hpp"
#include "firmware/estimation/parameter_models.hpp"
#include "firmware/math/guarded.hpp"
#include "firmware/math/real.hpp"

namespace windhover::estimation {

/// The limits every estimator in the slot obeys, from one BankConfig.
struct BaselineLimits {
  ModelLimits model{};        ///< b, g and the plausible ranges of the parameter models
  Real nominal_mass_kg = 0.0;
  Real mass_min_kg = 0.0;
  Real mass_max_kg = 0.0;
  Real mass_step_kg = 0.0;    ///< rate limit per tick
  Real dist_max_mps2 = 0.0;
  Real dist_step_mps2 = 0.0;  ///< rate limit per tick
};

BaselineLimits baseline_limits(const BankConfig& cfg) noexcept;

/// One estimated quantity's events, counted (windhover-sim --json: estimators.*).
struct BaselineChannelCounters {
  std::uint32_t samples = 0;             ///< valid parameter-model samples used
  std::uint32_t singular = 0;            ///< samples dropped: singular model (as the neural ones)
  std::uint32_t implausible = 0;         ///< samples dropped: outside the physical range
  std::uint32_t non_finite_targets = 0;  ///< samples dropped: not finite
  std::uint32_t clamped = 0;             ///< estimates bounded
  std::uint32_t rate_limited = 0;        ///< estimates rate-limited
  std::uint32_t projected = 0;           ///< internal state projected back into its range
  std::uint32_t resets_non_finite = 0;   ///< internal state not finite: back to the prior
};

struct BaselineCounters {
  BaselineChannelCounters mass{};
  BaselineChannelCounters dist_x{};
  BaselineChannelCounters dist_y{};
  std::uint32_t held_ticks = 0;  ///< ticks without period data (estimates held)
};

struct BaselineEstimates {
  Real mass_kg = 0.0;
  Real dist_x_mps2 = 0.0;
  Real dist_y_mps2 = 0.0;
};

/// Counts a dropped sample by its status; true if the sample is valid (and counted as used).
inline bool count_sample(const Target& t, BaselineChannelCounters& c) noexcept {
  switch (t.status) {
    case TargetStatus::kValid: ++c.samples; return true;
    case TargetStatus::kSingular: ++c.singular; return false;
    case TargetStatus::kImplausible: ++c.implausible; return false;
    case TargetStatus::kNonFinite: ++c.non_finite_targets; return false;
  }
  return false;
}

/// The protection every estimate passes last (the same as the neural estimators'): rate limit
/// against the previous estimate, then the physical bounds; both counted.
inline Real protect(Real raw, Real previous, Real max_step, Real lo, Real hi,
                    BaselineChannelCounters& c) noexcept {
  const math::Guarded<Real> limited = math::rate_limit(raw, previous, max_step);
  const math::Guarded<Real> bounded = math::clamp(limited.value, lo, hi);
  c.rate_limited += limited.intervened ? 1u : 0u;
  c.clamped += bounded.intervened ? 1u : 0u;
  return bounded.value;
}

/// The output stage both baselines share: the limits from the bank, the published estimates,
/// their protection and the counters. An estimator's step gives each quantity's sample to
/// mass() / dist(); a valid sample goes to the estimator's own update, whose raw estimate is
/// protected and published; a refused one is counted and the estimate held.
class BaselineOutput {
 public:
  /// Limits from bank, estimates at the prior (nominal mass, no disturbance), counters zero.
  void configure(const BankConfig& bank) noexcept {
    lim_ = baseline_limits(bank);
    out_ = {lim_.nominal_mass_kg, Real(0.0), Real(0.0)};
    cnt_ = BaselineCounters{};
  }
  [[nodiscard]] const BaselineLimits& limits() const noexcept { return lim_; }
  [[nodiscard]] const BaselineCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] const BaselineEstimates& estimates() const noexcept { return out_; }

  /// A tick without period data: the estimates are held.
  BaselineEstimates hold() noexcept {
    ++cnt_.held_ticks;
    return out_;
  }

  /// The mass target's sample t: when valid, estimate(counters) gives the raw mass [kg].
  template <class Estimate>
  void mass(const Target& t, Estimate&& estimate) noexcept {
    if (!count_sample(t, cnt_.mass)) return;
    const Real raw_kg = estimate(cnt_.mass);
    out_.mass_kg = protect(raw_kg, out_.mass_kg, lim_.mass_step_kg, lim_.mass_min_kg,
                           lim_.mass_max_kg, cnt_.mass);
  }

  /// X (kAxis 0) or Y (kAxis 1), the targets (22), (23): when valid, estimate(target value,
  /// counters) gives the raw disturbance [m/s^2].
  template <int kAxis, class Estimate>
  void dist(const Target& t, Estimate&& estimate) noexcept {
    static_assert(kAxis == 0 || kAxis == 1, "X or Y");
    BaselineChannelCounters& c = kAxis == 0 ? cnt_.dist_x : cnt_.dist_y;
    Real& out = kAxis == 0 ? out_.dist_x_mps2 : out_.dist_y_mps2;
    if (!count_sample(t, c)) return;
    const Real raw_mps2 = estimate(t.value, c);
    out = protect(raw_mps2, out, lim_.dist_step_mps2, -lim_.dist_max_mps2, lim_.dist_max_mps2, c);
  }

 private:
  BaselineLimits lim_{};
  BaselineEstimates out_{};
  BaselineCounters cnt_{};
};

}  // namespace windhover::estimation
