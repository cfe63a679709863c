// One adaptive neural estimator (section 3.3, Figure 5, Pseudocode 1): an MLP that maps the
// delayed vehicle outputs to a parameter, trained on the parameter model's targets.
//
// Schedule (Pseudocode 1): collect samples for the first collect_ticks (2 s), train on them
// offline (batch LM, the work cut into bounded units by the estimator bank), then learn online
// at every tick on a short window of the newest samples. Until the network is ready the
// estimate is the nominal value. At each tick the network is simulated first and then taught
// the new element, as in the pseudocode.
//
// Protection around the learning component: the estimate is rate-limited and bounded to the
// physically possible range; a non-finite output or weight, an LM step that finds no descent
// up to mu_max, or a window error above diverge_rms for diverge_ticks in a row resets the
// network (it collects and trains again) and the estimate falls back to nominal meanwhile.
// Everything is counted.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/estimation/estimator_counters.hpp"
#include "firmware/estimation/parameter_models.hpp"
#include "firmware/math/guarded.hpp"
#include "firmware/nn/lm_config.hpp"
#include "firmware/nn/mlp.hpp"
#include "firmware/nn/sample.hpp"

namespace windhover::estimation {

template <int In>
struct NeuralEstimatorConfig {
  std::array<nn::Range, static_cast<std::size_t>(In)> input_range{};
  nn::Range target_range{};
  Real nominal = 0.0;          ///< the value used while the network is not ready
  Real lo = 0.0;               ///< estimate bounds (physically possible values)
  Real hi = 0.0;
  Real max_step = 0.0;         ///< rate limit [unit per tick]
  int collect_ticks = 200;       ///< offline data window: 2 s
  int min_samples = 20;          ///< fewer valid samples than this: keep collecting
  nn::LmConfig lm{};
  Real diverge_rms = Real(0.5);      ///< window RMS error [normalised units] counted as divergence
  int diverge_ticks = 50;        ///< ... for this many ticks in a row
  std::uint64_t seed = 1;
};

template <int In, int Hidden, int Window, int Dataset>
class NeuralEstimator {
 public:
  using Net = nn::Mlp<Real, In, Hidden>;
  using SampleT = nn::Sample<Real, In>;
  using Input = std::array<Real, static_cast<std::size_t>(In)>;
  static constexpr int kWindow = Window;
  static constexpr int kDataset = Dataset;
  static_assert(Window >= 1 && Dataset >= 1, "the estimator needs a window and a data set");

  void configure(const NeuralEstimatorConfig<In>& cfg) noexcept {
    cfg_ = cfg;
    resets_ = 0;
    cnt_ = EstimatorCounters{};
    restart();
  }

  /// Starts from weights produced offline (by a host tool from a recorded flight): the
  /// network is ready at once and learns online from the first tick. False (and nothing
  /// changed) if the weights are not finite.
  bool load_weights(const typename Net::Params& w) noexcept {
    if (!w.allFinite()) return false;
    net_.params() = w;
    phase_ = EstimatorPhase::kOnline;
    from_weights_ = true;
    return true;
  }

  /// The estimate for this tick from the network's inputs in physical units (the tapped
  /// delay line): the network's prediction once it is ready, else the nominal value.
  Real estimate(const Input& x_phys, std::uint32_t tick) noexcept {
    tick_ = tick;
    for (int i = 0; i < In; ++i) x_(i) = cfg_.input_range[static_cast<std::size_t>(i)].to_unit(x_phys[static_cast<std::size_t>(i)]);
    if (phase_ != EstimatorPhase::kOnline) {
      ++cnt_.nominal_ticks;
      last_ = cfg_.nominal;
      return last_;
    }
    const Real raw = cfg_.target_range.from_unit(net_.forward(x_));
    if (!std::isfinite(raw) || !net_.finite()) {
      ++cnt_.resets_non_finite;
      reset();
      ++cnt_.nominal_ticks;
      last_ = cfg_.nominal;
      return last_;
    }
    const math::Guarded<Real> limited = math::rate_limit(raw, last_, cfg_.max_step);
    const math::Guarded<Real> bounded = math::clamp(limited.value, cfg_.lo, cfg_.hi);
    cnt_.rate_limited += limited.intervened ? 1u : 0u;
    cnt_.clamped += bounded.intervened ? 1u : 0u;
    last_ = bounded.value;
    return last_;
  }

  /// Teaches the element {target, inputs of the last estimate()} (Pseudocode 1): stored for
  /// the offline training while collecting, one online LM iteration once the network runs.
  /// max_trials > 0 bounds this iteration's mu trials below cfg.lm.max_trials (the bank's
  /// shared trial budget). Returns the mu trials made (0 without an online iteration).
  template <typename WindowTrainer>
  int learn(const Target& t, WindowTrainer& trainer, int max_trials = 0) noexcept {
    switch (t.status) {
      case TargetStatus::kValid: break;
      case TargetStatus::kSingular: ++cnt_.singular; return 0;
      case TargetStatus::kImplausible: ++cnt_.implausible; return 0;
      case TargetStatus::kNonFinite: ++cnt_.non_finite_targets; return 0;
    }
    ++cnt_.samples;
    const SampleT s{x_, cfg_.target_range.to_unit(t.value)};
    push_window(s);
    if (phase_ == EstimatorPhase::kCollect) {
      if (n_data_ < Dataset) data_[static_cast<std::size_t>(n_data_++)] = s;
      if (static_cast<int>(tick_ - collect_start_) + 1 >= cfg_.collect_ticks &&
          n_data_ >= cfg_.min_samples) {
        phase_ = EstimatorPhase::kAwaitBatch;
      }
      return 0;
    }
    if (phase_ != EstimatorPhase::kOnline) return 0;
    ++cnt_.online_steps;
    nn::LmConfig lm = cfg_.lm;
    if (max_trials > 0 && max_trials < lm.max_trials) lm.max_trials = max_trials;
    const auto r = trainer.iterate(net_, window_.data(), n_window_, lm);
    cnt_.online_trials += static_cast<std::uint32_t>(r.trials);
    switch (r.outcome) {
      case nn::LmOutcome::kImproved: ++cnt_.online_improved; break;
      case nn::LmOutcome::kNoImprovement: break;
      case nn::LmOutcome::kMuLimit: ++cnt_.resets_mu_limit; reset(); return r.trials;
      case nn::LmOutcome::kNonFinite: ++cnt_.resets_non_finite; reset(); return r.trials;
    }
    const Real rms = std::sqrt(r.sse_after / static_cast<Real>(n_window_));
    diverging_ticks_ = rms > cfg_.diverge_rms ? diverging_ticks_ + 1 : 0;
    if (diverging_ticks_ >= cfg_.diverge_ticks) {
      ++cnt_.resets_divergence;
      reset();
    }
    return r.trials;
  }

  /// While the network is not ready, the estimate the controller used in its place (a
  /// bootstrap's, estimation/bootstrap.hpp) becomes the reference of the rate limit, so that the
  /// network's first estimate is limited against what was flown, not against the nominal value.
  void follow(Real used) noexcept {
    if (phase_ != EstimatorPhase::kOnline) last_ = used;
  }

  [[nodiscard]] bool awaiting_batch() const noexcept { return phase_ == EstimatorPhase::kAwaitBatch; }

  /// Hands the offline data set to the (shared) batch trainer.
  template <typename BatchTrainer>
  void start_batch(BatchTrainer& batch, const nn::BatchSchedule& schedule = nn::BatchSchedule{}) noexcept {
    batch.start(net_, data_.data(), n_data_, cfg_.lm, schedule);
    phase_ = EstimatorPhase::kBatch;
  }

  /// The batch trainer has finished with this estimator's network.
  void finish_batch(bool ok) noexcept {
    ++cnt_.offline_trainings;
    if (!ok || !net_.finite()) {
      ++cnt_.resets_non_finite;
      reset();
      return;
    }
    phase_ = EstimatorPhase::kOnline;
  }

  [[nodiscard]] EstimatorPhase phase() const noexcept { return phase_; }
  [[nodiscard]] TrainingStatus training_status() const noexcept {
    TrainingStatus t;
    t.phase = phase_;
    t.from_weights = from_weights_;
    t.data_samples = n_data_;
    t.min_samples = cfg_.min_samples;
    t.collected_ticks = phase_ == EstimatorPhase::kCollect && n_data_ > 0
                            ? static_cast<int>(tick_ - collect_start_) + 1
                            : 0;
    t.collect_ticks = cfg_.collect_ticks;
    return t;
  }
  [[nodiscard]] bool ready() const noexcept { return phase_ == EstimatorPhase::kOnline; }
  [[nodiscard]] const EstimatorCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] const Net& net() const noexcept { return net_; }
  [[nodiscard]] Real last() const noexcept { return last_; }

 private:
  void restart() noexcept {
    net_.initialize(cfg_.seed + 0x100u * resets_);
    n_data_ = 0;
    n_window_ = 0;
    diverging_ticks_ = 0;
    collect_start_ = tick_;
    phase_ = EstimatorPhase::kCollect;
    last_ = cfg_.nominal;
  }
  void reset() noexcept {
    ++resets_;
    restart();
  }
  void push_window(const SampleT& s) noexcept {
    if (n_window_ < Window) {
      window_[static_cast<std::size_t>(n_window_++)] = s;
      return;
    }
    for (int i = 1; i < Window; ++i) window_[static_cast<std::size_t>(i - 1)] = window_[static_cast<std::size_t>(i)];
    window_[static_cast<std::size_t>(Window - 1)] = s;
  }

  NeuralEstimatorConfig<In> cfg_{};
  Net net_{};
  typename Net::Input x_ = Net::Input::Zero();
  std::array<SampleT, static_cast<std::size_t>(Dataset)> data_{};
  int n_data_ = 0;
  std::array<SampleT, static_cast<std::size_t>(Window)> window_{};
  int n_window_ = 0;
  int diverging_ticks_ = 0;
  std::uint32_t tick_ = 0;
  std::uint32_t collect_start_ = 0;
  std::uint32_t resets_ = 0;
  EstimatorPhase phase_ = EstimatorPhase::kCollect;
  bool from_weights_ = false;
  Real last_ = 0.0;
  EstimatorCounters cnt_{};
};

}  // namespace windhover::estimation
