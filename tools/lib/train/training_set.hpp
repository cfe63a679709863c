// The estimators' training data rebuilt from a recorded flight, and the host-side offline
// training of the three networks with the firmware's batch Levenberg-Marquardt.
//
// For every control period [t_k, t_k+1] of the recording the firmware's PeriodData is rebuilt
// by the flight task's own app::PeriodRecorder: mean acceleration (v_k+1 - v_k) / Ts (the
// plant's boxcar accelerometer, docs/model.md), attitude at both ends, u1 of the RawCommand
// values sent at tick k, and the mass estimate the controller used at tick k. The network inputs come from the same tapped
//   delay lines as EstimatorBank::step and the targets from the firmware's parameter models
//   (firmware/estimation/parameter_models.hpp); a target the models call singular,
//   implausible or non-finite is dropped and counted, as on the vehicle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "firmware/control/vehicle.hpp"
#include "firmware/estimation/estimator_bank.hpp"
#include "firmware/estimation/parameter_models.hpp"
#include "firmware/nn/batch_trainer.hpp"
#include "tools/lib/train/recorded_flight.hpp"

namespace windhover::tools {

using estimation::EstimatorNet;
using NetSample = nn::Sample<double, EstimatorNet::kInputs>;

/// The bank configuration of a flight with default vehicle parameters, as FlightTask builds
/// it (nominal mass and thrust coefficient from the vehicle, g from control/vehicle.hpp).
estimation::BankConfig default_bank_config();

/// The firmware's input/target normalisation of the three networks, taken from the firmware's
/// own estimator configurations (estimation::mass_estimator_config, dist_estimator_config).
/// kInputLayoutVersion (weights_file.hpp) names this layout.
struct NetNormalisation {
  std::array<nn::Range, EstimatorNet::kInputs> input{};
  nn::Range target{};
};
struct BankNormalisation {
  NetNormalisation mass;
  NetNormalisation dist;  ///< X and Y share it
};
BankNormalisation bank_normalisation(const estimation::BankConfig& cfg);

/// The firmware's tapped delay lines (estimation::InputTaps) plus the normalisation: feed the
/// periods in flight order; a missed period is simply not fed (the bank holds its lines then too).
class InputBuilder {
 public:
  explicit InputBuilder(const estimation::BankConfig& cfg);
  struct Inputs {
    EstimatorNet::Input mass;    ///< normalised
    EstimatorNet::Input dist_x;
    EstimatorNet::Input dist_y;
  };
  Inputs push(const estimation::PeriodData& p);
  void reset() { taps_.reset(); }
  [[nodiscard]] const BankNormalisation& normalisation() const { return norm_; }

 private:
  BankNormalisation norm_;
  estimation::InputTaps taps_{};
};

/// One control period rebuilt from rows k and k+1.
struct RecordedPeriod {
  std::size_t row = 0;  ///< k
  estimation::PeriodData data{};
};

/// The periods of a flight, in order. Periods whose first row has no controller columns, or
/// whose rows are not one control period apart, are left out and counted in skipped;
/// new_segment marks each period that follows such a gap (the delay lines restart there).
struct FlightPeriods {
  std::vector<RecordedPeriod> periods;
  std::vector<bool> new_segment;
  std::size_t skipped = 0;
};
FlightPeriods periods_of(const RecordedFlight& flight,
                         const control::VehicleParams& vehicle = control::VehicleParams{});

struct DropCounts {
  std::size_t singular = 0;
  std::size_t implausible = 0;
  std::size_t non_finite = 0;
  [[nodiscard]] std::size_t total() const { return singular + implausible + non_finite; }
};

struct NetData {
  std::vector<NetSample> samples;  ///< normalised inputs and targets
  DropCounts dropped;
};

struct TrainingSet {
  NetData mass, dist_x, dist_y;
  std::size_t periods = 0;          ///< control periods rebuilt
  std::size_t skipped_periods = 0;  ///< rows without a following period (no command, gap)
};

/// Appends the samples of one flight.
void add_flight(const RecordedFlight& flight, const estimation::BankConfig& cfg, TrainingSet& set);

struct TrainResult {
  std::size_t samples = 0;
  int epochs = 0;            ///< accepted LM steps
  double sse_initial = 0.0;  ///< over the normalised targets
  double sse_final = 0.0;
  nn::LmOutcome outcome = nn::LmOutcome::kNoImprovement;
  bool finite = false;       ///< the trained weights are all finite
};

/// Initialises net (Nguyen-Widrow, seed) and trains it on data with the firmware's batch
/// trainer (nn::BatchTrainer, the P x P form the vehicle uses for its 2 s data set).
TrainResult train_network(EstimatorNet& net, const std::vector<NetSample>& data,
                          std::uint64_t seed, const nn::LmConfig& lm);

const char* outcome_name(nn::LmOutcome outcome);

}  // namespace windhover::tools
