// The three adaptive neural estimators of the paper (mass; wind disturbance on X; on Y) with
// their parameter models, tapped delay lines, and the one workspace they share for training.
//
// Network inputs (section 3.3; two taps of the acceleration, one of each angle for X and Y,
// so all three networks have 4 inputs and P = 20 (4 + 2) + 1 = 121 parameters):
//   mass: Zdd(i-1), Zdd(i-2), c(i-1), c(i-2)      c = cos(theta) cos(phi)
//   X:    Xdd(i-1), Xdd(i-2), theta(i-1), phi(i-1)
//   Y:    Ydd(i-1), Ydd(i-2), theta(i-1), phi(i-1)
// where Xdd(i-1) is the mean acceleration over [t_{i-1}, t_i] and the angles are at t_{i-1}.
//
// The offline trainings share one batch workspace (the 121 x 121 normal matrix and its LDLT
// factor): mass first, then X, then Y, each as soon as its data set is complete, with at most
// batch_units_per_tick units of work per control tick (docs/estimators.md has the bound).
#pragma once

#include <array>
#include <cstdint>

#include "firmware/control/vehicle.hpp"
#include "firmware/estimation/bank_config.hpp"
#include "firmware/estimation/estimator_counters.hpp"
#include "firmware/estimation/neural_estimator.hpp"
#include "firmware/estimation/parameter_models.hpp"
#include "firmware/nn/batch_trainer.hpp"
#include "firmware/nn/window_trainer.hpp"
#include "hal/stage_probe.hpp"

namespace windhover::estimation {

using MassEstimator = NeuralEstimator<kNetInputs, kHiddenUnits, kMassWindow, kOfflineSamples>;
using DistEstimator = NeuralEstimator<kNetInputs, kHiddenUnits, kDistWindow, kOfflineSamples>;
using EstimatorNet = MassEstimator::Net;
static_assert(EstimatorNet::kParams == 121, "P = Hidden (In + 2) + 1");

/// The tapped delay lines that make the three networks' inputs (physical units; the layout in
/// this file's header). Public so that host tools (windhover-train) build exactly these inputs.
class InputTaps {
 public:
  struct Inputs {
    std::array<Real, kNetInputs> mass{};
    std::array<Real, kNetInputs> dist_x{};
    std::array<Real, kNetInputs> dist_y{};
  };
  /// Takes the period that just ended; the first period also fills the older taps.
  Inputs push(const PeriodData& period) noexcept;
  void reset() noexcept { have_history_ = false; }

 private:
  // Index 0 is the newest (i-1), 1 is (i-2).
  std::array<Real, 2> acc_z_{}, cc_{}, acc_x_{}, acc_y_{};
  bool have_history_ = false;
};

/// The estimators' configurations (input and target ranges, bounds, schedule) for a bank
/// configuration: what the bank uses, for host tools too (model_limits: bank_config.hpp).
NeuralEstimatorConfig<kNetInputs> mass_estimator_config(const BankConfig& cfg) noexcept;
NeuralEstimatorConfig<kNetInputs> dist_estimator_config(const BankConfig& cfg,
                                                        std::uint64_t seed) noexcept;

/// What the estimators give the controller for one tick.
struct BankEstimates {
  Real mass_kg = 0.0;
  Real dist_x_mps2 = 0.0;
  Real dist_y_mps2 = 0.0;
  bool mass_ready = false;
  bool dist_x_ready = false;
  bool dist_y_ready = false;
};

/// What the learning of one period needs, captured by the control part of its tick: the
/// fixed-size hand-off between EstimatorBank's two sides (estimate()/hold() fill it, learn()
/// takes it; docs/timing.md, "Pre-emptible learning"). Everything by value: the control part
/// of the next tick may run before this job is learnt.
struct LearningJob {
  enum class Kind : std::uint8_t {
    kNone,    ///< nothing to learn (no estimate this tick, or not neuro)
    kPeriod,  ///< the period that ended: online iterations, then offline units
    kHeld,    ///< a tick without period data: offline units only
  };
  Kind kind = Kind::kNone;
  PeriodData period{};
  /// The networks' normalised inputs the control simulated for this period (the samples).
  EstimatorNet::Input x_mass = EstimatorNet::Input::Zero();
  EstimatorNet::Input x_dist_x = EstimatorNet::Input::Zero();
  EstimatorNet::Input x_dist_y = EstimatorNet::Input::Zero();
  std::uint32_t tick = 0;  ///< the networks' clock at this period
};

/// Two sides (docs/timing.md, "Pre-emptible learning"): the control side, estimate(period, job)
/// and hold(job), runs the networks' forward passes on their published weights and fills the
/// period's LearningJob; the learning side, learn(job), runs the online LM iterations and the
/// offline units and publishes the trained weights. The two touch disjoint state except
/// through the job and each network's publication (neural_estimator.hpp), so the control of a
/// later tick may pre-empt a learn() on one core. The one-context API (estimate(period),
/// learn(), hold(), step()) keeps a job inside and calls both sides.
class EstimatorBank {
 public:
  explicit EstimatorBank(const BankConfig& cfg = BankConfig{}) noexcept;

  /// One tick with the data of the period that just ended: simulate the networks (the
  /// estimates for this tick), then compute the targets and teach them. period.mass_est_kg
  /// must be the mass estimate the controller used for that period. step() is estimate()
  /// followed by learn().
  BankEstimates step(const PeriodData& period) noexcept;
  /// The first half of step(): the estimates for this tick (the networks' forward passes). The
  /// period is kept for learn(), which the flight task calls after the rotor command has gone
  /// out, so that the command's latency does not include the learning (docs/timing.md,
  /// "Learning after the command"). The estimates do not depend on the learning of this tick,
  /// so the split changes no result. An estimate() with a period still unlearnt learns it first.
  BankEstimates estimate(const PeriodData& period) noexcept;
  /// The second half of step(): the online LM iterations and the offline training units of
  /// the period estimate() kept. After hold() (no period) the offline training under way still
  /// gets its units for the tick, unless offline_on_hold is false (the failsafe sheds learning).
  void learn(bool offline_on_hold = true) noexcept;
  /// A tick without period data (a missed snapshot): the estimates are held.
  BankEstimates hold() noexcept;
  /// The estimates the controller used this tick (a bootstrap's, or its blend): the reference
  /// of each network's rate limit while it is not ready (NeuralEstimator::follow).
  void follow(Real mass_kg, Real dist_x_mps2, Real dist_y_mps2) noexcept {
    const std::uint8_t slot = front_;
    mass_.follow(mass_kg, slot);
    dist_x_.follow(dist_x_mps2, slot);
    dist_y_.follow(dist_y_mps2, slot);
  }

  /// The control side of estimate(period): the forward passes; job: the period's learning.
  BankEstimates estimate(const PeriodData& period, LearningJob& job) noexcept;
  /// The control side of hold(): the estimates held; job: the tick's offline units.
  BankEstimates hold(LearningJob& job) noexcept;
  /// The learning side: the job of one tick (a reset the control requested first; learn()'s
  /// offline_on_hold for a held tick).
  void learn(const LearningJob& job, bool offline_on_hold = true) noexcept;

  [[nodiscard]] const BankCounters& counters() const noexcept { return cnt_; }
  [[nodiscard]] BankCounters snapshot_counters() const noexcept;
  [[nodiscard]] const MassEstimator& mass() const noexcept { return mass_; }
  [[nodiscard]] const DistEstimator& dist_x() const noexcept { return dist_x_; }
  [[nodiscard]] const DistEstimator& dist_y() const noexcept { return dist_y_; }
  /// The copy of the networks the control side reads (NeuralEstimator::published()).
  [[nodiscard]] std::uint8_t published_slot() const noexcept { return front_; }
  /// Weights from a host tool (pretrained); false if any is not finite.
  bool load_weights(const EstimatorNet::Params& mass, const EstimatorNet::Params& dist_x,
                    const EstimatorNet::Params& dist_y) noexcept;
  /// Timing hook: stage boundaries of step() (FlightTask::set_stage_probe sets it).
  void set_stage_probe(hal::StageProbe* probe) noexcept { probe_ = probe; }
  /// The shared offline trainer (its phase tells timing tools which unit comes next).
  [[nodiscard]] const nn::BatchTrainer<EstimatorNet, kBatchRowsPerUnit>& batch() const noexcept {
    return batch_;
  }

 private:
  /// online_cost: packing (WorkCosts); true when a training ended (its network changed phase).
  bool schedule_batch(long online_cost) noexcept;
  void publish() noexcept;  ///< the three networks' weights to the control side, at once

  BankConfig cfg_;
  ModelLimits limits_{};
  MassEstimator mass_{};
  DistEstimator dist_x_{};
  DistEstimator dist_y_{};
  nn::WindowTrainer<EstimatorNet, kMassWindow> mass_trainer_{};
  nn::WindowTrainer<EstimatorNet, kDistWindow> dist_trainer_{};
  nn::BatchTrainer<EstimatorNet, kBatchRowsPerUnit> batch_{};
  int batch_owner_ = -1;  ///< 0 mass, 1 X, 2 Y, -1 idle
  // The control side's state.
  InputTaps taps_{};
  LearningJob pending_{};       ///< the one-context API's job (estimate() kept it for learn())
  volatile std::uint8_t front_ = 0;  ///< the networks' published copy; written by publish() only
  bool have_period_ = false;    ///< a period has been given (tick_ counts every tick from then)
  std::uint32_t tick_ = 0;      ///< the networks' clock
  BankEstimates last_{};
  BankCounters cnt_{};          ///< held_ticks: control side; batch_units: learning side
  hal::StageProbe* probe_ = nullptr;
};

}  // namespace windhover::estimation
