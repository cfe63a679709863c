// Stage probe: how timing tools see the stages of one control tick.
//
// The flight task and the estimator bank call enter(stage) at every stage boundary (the
// stage entered runs until the next enter() or end_tick()). A host tool implements the probe
// with a monotonic clock, the Cortex-M7 image with the board's free-running counter. Without
// a probe (the default) each boundary costs one null test and nothing else is compiled in.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace windhover::hal {

/// The stages of a tick. They run in this order except the learn and train stages, which run
/// last, after the rotor command has gone out (encode). Decode covers the port drain, the snapshot,
/// the reference and the estimators' input taps; a learn stage covers the target of the
/// parameter model and the estimator's collecting or online LM iteration; the train stages
/// are the units of the shared offline (batch) trainer; position law includes the outer PIDs;
/// encode covers the rotor command quantisation, the CAN encode, the send and NodeStatus.
/// On real sensors (issue 22) the onboard EKF adds its own: nav_predict_output (before the
/// command: the output predictor's step for the new IMU interval and the queueing of the aiding
/// samples, NavInput::take) and, after the command, nav_aiding_decode (the reassembly and
/// decoding of the tick's GNSS, barometer and magnetometer messages, NavInput::update), then in
/// Ekf::update nav_predict (the delayed horizon's step with the covariance propagation),
/// nav_fuse_gnss / _mocap / _baro / _mag (one entry per sample fused on the horizon) and
/// nav_output (the covariance hygiene and the output's replay from the horizon to the present).
enum class Stage : std::uint8_t {
  kDecode,
  kMassForward,
  kDistXForward,
  kDistYForward,
  kMassLearn,
  kDistXLearn,
  kDistYLearn,
  kTrainAccumulate,
  kTrainSolve,
  kTrainTrial,
  kPositionLaw,
  kAttitude,
  kMixer,
  kEncode,
  kNavPredictOutput,
  kNavAidingDecode,
  kNavPredict,
  kNavFuseGnss,
  kNavFuseMocap,
  kNavFuseBaro,
  kNavFuseMag,
  kNavOutput,
};
inline constexpr std::size_t kStageCount = 22;

inline constexpr std::array<std::string_view, kStageCount> kStageNames = {
    "decode",       "mass_forward",     "dist_x_forward", "dist_y_forward", "mass_learn",
    "dist_x_learn", "dist_y_learn",     "train_accumulate", "train_solve",  "train_trial",
    "position_law", "attitude",         "mixer",          "encode",         "nav_predict_output",
    "nav_aiding_decode", "nav_predict", "nav_fuse_gnss", "nav_fuse_mocap", "nav_fuse_baro",
    "nav_fuse_mag", "nav_output"};

[[nodiscard]] constexpr std::string_view name(Stage s) noexcept {
  return kStageNames[static_cast<std::size_t>(s)];
}

/// Probes are never deleted through this interface: the protected, non-virtual destructor keeps
/// a deleting destructor (and with it operator delete) out of a bare-metal image (as CanPort).
class StageProbe {
 public:
  virtual void begin_tick() noexcept = 0;
  virtual void enter(Stage stage) noexcept = 0;
  virtual void end_tick() noexcept = 0;

 protected:
  ~StageProbe() = default;
};

/// The boundary call the firmware makes: nothing without a probe.
inline void enter_stage(StageProbe* probe, Stage stage) noexcept {
  if (probe != nullptr) probe->enter(stage);
}

}  // namespace windhover::hal
