// What the neural estimators count (EstimatorBank::counters()), apart from the estimators
// themselves: the runner's results and the summaries carry these without reaching the
// networks' headers (and Eigen).
#pragma once

#include <cstdint>

namespace windhover::estimation {

struct EstimatorCounters {
  std::uint32_t samples = 0;          ///< valid targets learnt from
  std::uint32_t singular = 0;         ///< targets dropped: singular model (section 3.3)
  std::uint32_t implausible = 0;      ///< targets dropped: outside the physical range
  std::uint32_t non_finite_targets = 0;
  std::uint32_t offline_trainings = 0;
  std::uint32_t online_steps = 0;     ///< online LM iterations
  std::uint32_t online_improved = 0;  ///< ... that took a step
  std::uint32_t online_trials = 0;    ///< mu trials those iterations made (each a solve)
  std::uint32_t clamped = 0;          ///< estimates bounded
  std::uint32_t rate_limited = 0;     ///< estimates rate-limited
  std::uint32_t nominal_ticks = 0;    ///< ticks the controller got the nominal value
  std::uint32_t resets_non_finite = 0;
  std::uint32_t resets_divergence = 0;
  std::uint32_t resets_mu_limit = 0;
};

enum class EstimatorPhase : std::uint8_t { kCollect, kAwaitBatch, kBatch, kOnline };

/// Where an estimator's training stands (what a report says when a network never trained).
struct TrainingStatus {
  EstimatorPhase phase = EstimatorPhase::kCollect;
  bool from_weights = false;   ///< started from loaded weights (no offline training needed)
  int data_samples = 0;        ///< valid samples in the current offline data set
  int min_samples = 0;         ///< the data set needs at least this many ...
  int collected_ticks = 0;     ///< ... and collection has lasted this many ticks ...
  int collect_ticks = 0;       ///< ... of this many
};

struct BankCounters {
  EstimatorCounters mass{};
  EstimatorCounters dist_x{};
  EstimatorCounters dist_y{};
  std::uint32_t batch_units = 0;  ///< offline work units done
  std::uint32_t held_ticks = 0;   ///< ticks without period data (estimates held)
  /// Where each network's training stands (snapshot_counters() fills them).
  TrainingStatus mass_training{};
  TrainingStatus dist_x_training{};
  TrainingStatus dist_y_training{};
};

}  // namespace windhover::estimation
