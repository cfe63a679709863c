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
//
// Control and learning (docs/timing.md, "Pre-emptible learning"): forward() is the control
// side, learn(), start_batch(), finish_batch(), settle() and load_weights() the learning side.
// The control side never reads the network the learning trains: it simulates the last
// *published* copy. Two copies are kept; publish() writes the one the control does not read
// and flips the index the control reads once at its start. A learning-side method publishes
// when it ends, unless set_auto_publish(false): the estimator bank stages its three networks
// into the copy its own index does not name and flips that one index (stage(), forward(.., slot)),
// so that a control part sees the three networks of one period.
// This holds on one core where the control pre-empts the learning and is never pre-empted by it
// (an interrupt over the main loop): while the control runs, no publication is under way. A
// non-finite output found by the control is not reset there: the control falls back to nominal,
// counts it and requests the reset, which the learning side does at its next settle() (the
// same tick in lockstep, so the results are those of a reset on the spot). The counters the
// control increments are its own (counters() adds them up).
#pragma once

#include <atomic>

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
    ctl_ = EstimatorCounters{};
    reset_requested_ = false;
    settled_ = false;
    last_ = cfg_.nominal;
    restart();
    publish();
  }

  /// Starts from weights produced offline (by a host tool from a recorded flight): the
  /// network is ready at once and learns online from the first tick. False (and nothing
  /// changed) if the weights are not finite.
  bool load_weights(const typename Net::Params& w) noexcept {
    if (!w.allFinite()) return false;
    net_.params() = w;
    phase_ = EstimatorPhase::kOnline;
    from_weights_ = true;
    publish();
    return true;
  }

  /// The estimate for this tick from the network's inputs in physical units (the tapped
  /// delay line), then settle(): forward() and the learning side's reset at once, for a caller
  /// that runs both in one context (tests, host tools).
  Real estimate(const Input& x_phys, std::uint32_t tick) noexcept {
    const Real e = forward(x_phys, tick);
    settle(tick);
    return e;
  }

  /// The control side: the published network's prediction once it is ready, else the nominal
  /// value. Keeps the normalised input (input()) for the period's learning job. A non-finite
  /// output gives nominal and requests a reset (settle()).
  Real forward(const Input& x_phys, std::uint32_t tick) noexcept {
    const std::uint8_t slot = front_;  // the one read of the index: this tick's network
    std::atomic_signal_fence(std::memory_order_acquire);
    return forward(x_phys, tick, slot);
  }
  /// forward() from copy slot (an owner's index, read once by the owner: stage()).
  Real forward(const Input& x_phys, std::uint32_t tick, std::uint8_t slot) noexcept {
    tick_ = tick;
    for (int i = 0; i < In; ++i) x_(i) = cfg_.input_range[static_cast<std::size_t>(i)].to_unit(x_phys[static_cast<std::size_t>(i)]);
    const Published& pub = pub_[slot & 1u];
    if (!pub.online || reset_requested_) {
      ++ctl_.nominal_ticks;
      last_ = cfg_.nominal;
      return last_;
    }
    const Real raw = cfg_.target_range.from_unit(pub.net.forward(x_));
    if (!std::isfinite(raw) || !pub.net.finite()) {
      ++ctl_.resets_non_finite;
      reset_requested_ = true;
      ++ctl_.nominal_ticks;
      last_ = cfg_.nominal;
      return last_;
    }
    const math::Guarded<Real> limited = math::rate_limit(raw, last_, cfg_.max_step);
    const math::Guarded<Real> bounded = math::clamp(limited.value, cfg_.lo, cfg_.hi);
    ctl_.rate_limited += limited.intervened ? 1u : 0u;
    ctl_.clamped += bounded.intervened ? 1u : 0u;
    last_ = bounded.value;
    return last_;
  }

  /// The control side: whether the published network gives this tick's estimate.
  [[nodiscard]] bool published_ready() const noexcept { return published_ready(front_); }
  [[nodiscard]] bool published_ready(std::uint8_t slot) const noexcept {
    return pub_[slot & 1u].online && !reset_requested_;
  }
  /// The normalised input of the last forward() (the learning job carries it).
  [[nodiscard]] const typename Net::Input& input() const noexcept { return x_; }

  /// The learning side: the reset the control requested (a non-finite output), with the tick
  /// of the period being learnt; nothing if none is pending.
  /// The request stays set until the reset network is published (on_published()), so that a
  /// control part in between neither uses the old copy nor requests the reset again.
  /// true when it reset the network.
  bool settle(std::uint32_t tick) noexcept {
    if (!reset_requested_ || settled_) return false;
    learn_tick_ = tick;
    reset();
    settled_ = true;
    if (auto_publish_) publish();
    return true;
  }

  /// The learning side: the shadow copy becomes the one forward() reads (module comment).
  void publish() noexcept {
    const std::uint8_t back = static_cast<std::uint8_t>(front_ ^ 1u);
    stage(back);
    std::atomic_signal_fence(std::memory_order_release);  // the copy before the index
    front_ = back;
    on_published();
  }
  /// An owner with its own index has flipped it: a settled reset is now what forward() reads.
  void on_published() noexcept {
    if (!settled_) return;
    std::atomic_signal_fence(std::memory_order_release);
    settled_ = false;
    reset_requested_ = false;
  }
  /// The learning side, for an owner with its own index: writes copy slot (the one its index
  /// does not name); the owner then flips its index.
  void stage(std::uint8_t slot) noexcept {
    pub_[slot & 1u].net = net_;
    pub_[slot & 1u].online = phase_ == EstimatorPhase::kOnline;
  }
  /// false: only publish() publishes (the owner publishes several estimators at once).
  void set_auto_publish(bool on) noexcept { auto_publish_ = on; }
  /// The network forward() reads.
  [[nodiscard]] const Net& published(std::uint8_t slot) const noexcept { return pub_[slot & 1u].net; }

  /// Teaches the element {target, inputs of the last estimate()} (Pseudocode 1): stored for
  /// the offline training while collecting, one online LM iteration once the network runs.
  /// max_trials > 0 bounds this iteration's mu trials below cfg.lm.max_trials (the bank's
  /// shared trial budget). Returns the mu trials made (0 without an online iteration).
  template <typename WindowTrainer>
  int learn(const Target& t, WindowTrainer& trainer, int max_trials = 0) noexcept {
    return learn(t, x_, tick_, trainer, max_trials);
  }

  /// The learning side: teaches {target, x} of the period of tick (the learning job's
  /// normalised input and tick), then publishes the network.
  template <typename WindowTrainer>
  int learn(const Target& t, const typename Net::Input& x, std::uint32_t tick,
            WindowTrainer& trainer, int max_trials) noexcept {
    learn_tick_ = tick;
    const int trials = teach(t, x, trainer, max_trials);
    if (auto_publish_) publish();
    return trials;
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
    } else {
      phase_ = EstimatorPhase::kOnline;
    }
    if (auto_publish_) publish();
  }

 private:
  template <typename WindowTrainer>
  int teach(const Target& t, const typename Net::Input& x, WindowTrainer& trainer,
            int max_trials) noexcept {
    switch (t.status) {
      case TargetStatus::kValid: break;
      case TargetStatus::kSingular: ++cnt_.singular; return 0;
      case TargetStatus::kImplausible: ++cnt_.implausible; return 0;
      case TargetStatus::kNonFinite: ++cnt_.non_finite_targets; return 0;
    }
    ++cnt_.samples;
    const SampleT s{x, cfg_.target_range.to_unit(t.value)};
    push_window(s);
    if (phase_ == EstimatorPhase::kCollect) {
      if (n_data_ < Dataset) data_[static_cast<std::size_t>(n_data_++)] = s;
      if (static_cast<int>(learn_tick_ - collect_start_) + 1 >= cfg_.collect_ticks &&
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

 public:
  /// The control side: while the published network (copy slot) is not ready, the estimate the
  /// controller used in its place (a bootstrap's, estimation/bootstrap.hpp) becomes the
  /// reference of the rate limit, so that the network's first estimate is limited against what
  /// was flown, not against the nominal value.
  void follow(Real used, std::uint8_t slot) noexcept {
    if (!published_ready(slot)) last_ = used;
  }

  [[nodiscard]] EstimatorPhase phase() const noexcept { return phase_; }
  [[nodiscard]] TrainingStatus training_status() const noexcept {
    TrainingStatus t;
    t.phase = phase_;
    t.from_weights = from_weights_;
    t.data_samples = n_data_;
    t.min_samples = cfg_.min_samples;
    t.collected_ticks = phase_ == EstimatorPhase::kCollect && n_data_ > 0
                            ? static_cast<int>(learn_tick_ - collect_start_) + 1
                            : 0;
    t.collect_ticks = cfg_.collect_ticks;
    return t;
  }
  [[nodiscard]] bool ready() const noexcept { return phase_ == EstimatorPhase::kOnline; }
  /// The learning side's counters with the control side's (forward()) added.
  [[nodiscard]] EstimatorCounters counters() const noexcept {
    EstimatorCounters c = cnt_;
    c.nominal_ticks = ctl_.nominal_ticks;
    c.rate_limited = ctl_.rate_limited;
    c.clamped = ctl_.clamped;
    c.resets_non_finite += ctl_.resets_non_finite;
    return c;
  }
  [[nodiscard]] const Net& net() const noexcept { return net_; }
  [[nodiscard]] Real last() const noexcept { return last_; }

 private:
  void restart() noexcept {
    net_.initialize(cfg_.seed + 0x100u * resets_);
    n_data_ = 0;
    n_window_ = 0;
    diverging_ticks_ = 0;
    collect_start_ = learn_tick_;
    phase_ = EstimatorPhase::kCollect;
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

  struct Published {
    Net net{};
    bool online = false;
  };

  NeuralEstimatorConfig<In> cfg_{};
  Net net_{};  ///< the network the learning trains (the shadow)
  // The control side's state.
  Published pub_[2]{};
  volatile std::uint8_t front_ = 0;  ///< written by publish() only
  volatile bool reset_requested_ = false;  ///< set by forward(), cleared by settle()
  bool auto_publish_ = true;
  bool settled_ = false;  ///< the requested reset is done, not yet published
  typename Net::Input x_ = Net::Input::Zero();
  std::uint32_t tick_ = 0;
  Real last_ = 0.0;
  EstimatorCounters ctl_{};  ///< nominal_ticks, rate_limited, clamped, resets_non_finite
  // The learning side's state.
  std::array<SampleT, static_cast<std::size_t>(Dataset)> data_{};
  int n_data_ = 0;
  std::array<SampleT, static_cast<std::size_t>(Window)> window_{};
  int n_window_ = 0;
  int diverging_ticks_ = 0;
  std::uint32_t learn_tick_ = 0;  ///< the tick of the period last learnt
  std::uint32_t collect_start_ = 0;
  std::uint32_t resets_ = 0;
  EstimatorPhase phase_ = EstimatorPhase::kCollect;
  bool from_weights_ = false;
  EstimatorCounters cnt_{};
};

}  // namespace windhover::estimation
