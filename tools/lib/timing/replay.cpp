#include "tools/lib/timing/replay.hpp"

#include <memory>

#include "firmware/app/flight_task.hpp"
#include "firmware/can/dronecan.hpp"

namespace windhover::tools::wcet {

namespace {

class ReplayPort final : public hal::CanPort {
 public:
  /// The tick's frames, received at now_us (the recording's clock: the tick in its episode).
  void load(const hal::CanFrame* f, std::size_t n, std::uint64_t now_us) noexcept {
    next_ = f;
    end_ = f + n;
    now_us_ = now_us;
    digest_ = 0;
  }
  hal::SendStatus send(const hal::CanFrame& f) noexcept override {
    can::dronecan::RawCommand cmd;
    can::dronecan::TransferInfo info;
    if (can::dronecan::decode_raw_command(f, cmd, info) == can::dronecan::Status::kOk) {
      digest_ = frame_digest(f);
    }
    return hal::SendStatus::kOk;
  }
  bool receive(hal::ReceivedFrame& out) noexcept override {
    if (next_ == end_) return false;
    out.frame = *next_++;
    out.timestamp_us = now_us_;
    return true;
  }
  [[nodiscard]] std::uint32_t digest() const noexcept { return digest_; }

 private:
  const hal::CanFrame* next_ = nullptr;
  const hal::CanFrame* end_ = nullptr;
  std::uint64_t now_us_ = 0;
  std::uint32_t digest_ = 0;
};

struct Snap {
  std::array<std::uint8_t, 3> phase{};
  std::array<std::uint32_t, 3> trials{};
  std::array<std::uint32_t, 3> resets{};
  std::uint64_t missed = 0;
};

std::uint32_t resets(const estimation::EstimatorCounters& c) noexcept {
  return c.resets_non_finite + c.resets_divergence + c.resets_mu_limit;
}

Snap snap(const app::FlightTask& fc) {
  Snap s;
  const estimation::EstimatorBank& b = fc.estimator().bank();
  s.phase = {static_cast<std::uint8_t>(b.mass().phase()), static_cast<std::uint8_t>(b.dist_x().phase()),
             static_cast<std::uint8_t>(b.dist_y().phase())};
  s.trials = {b.mass().counters().online_trials, b.dist_x().counters().online_trials,
              b.dist_y().counters().online_trials};
  s.resets = {resets(b.mass().counters()), resets(b.dist_x().counters()), resets(b.dist_y().counters())};
  s.missed = fc.counters().missed_snapshots;
  return s;
}

constexpr std::array<const char*, 3> kNet = {"mass", "dist_x", "dist_y"};
constexpr auto kOnline = static_cast<std::uint8_t>(estimation::EstimatorPhase::kOnline);
constexpr auto kCollect = static_cast<std::uint8_t>(estimation::EstimatorPhase::kCollect);
constexpr auto kBatch = static_cast<std::uint8_t>(estimation::EstimatorPhase::kBatch);

}  // namespace

std::string_view name(PhaseCategory c) noexcept {
  switch (c) {
    case PhaseCategory::kReset: return "protection_reset";
    case PhaseCategory::kOfflineSolve: return "offline_training_solve";
    case PhaseCategory::kOfflineAccumulate: return "offline_training_accumulate";
    case PhaseCategory::kOfflineTrial: return "offline_training_trial";
    case PhaseCategory::kOnlineAllTrials: return "online_all_mu_trials";
    case PhaseCategory::kOnline: return "online";
    case PhaseCategory::kCollecting: return "collecting";
    case PhaseCategory::kHeld: return "snapshot_missed_held";
    case PhaseCategory::kBaseline: return "baseline_update";
  }
  return "unknown";
}

PhaseCategory category(const TickPhase& p) noexcept {
  if (!p.neuro) return p.snapshot ? PhaseCategory::kBaseline : PhaseCategory::kHeld;
  if (!p.snapshot) return PhaseCategory::kHeld;
  if (p.reset[0] || p.reset[1] || p.reset[2]) return PhaseCategory::kReset;
  if (p.units[1] > 0) return PhaseCategory::kOfflineSolve;
  if (p.units[0] > 0) return PhaseCategory::kOfflineAccumulate;
  if (p.units[2] > 0) return PhaseCategory::kOfflineTrial;
  int online = 0;
  bool all = true;
  for (int i = 0; i < 3; ++i) {
    if (p.before[static_cast<std::size_t>(i)] != kOnline) continue;
    ++online;
    all = all && p.trials[static_cast<std::size_t>(i)] >= p.max_trials;
  }
  if (online > 0) return all ? PhaseCategory::kOnlineAllTrials : PhaseCategory::kOnline;
  return PhaseCategory::kCollecting;
}

std::string describe(const TickPhase& p) {
  if (!p.neuro) {
    // The baselines have one phase: the same update every tick (nominal: none at all).
    const std::string est(estimation::name(p.estimator));
    if (!p.snapshot) return est + ": snapshot missed, estimates held";
    switch (p.estimator) {
      case estimation::Mode::kNominal: return "nominal: no estimator (the nominal model)";
      case estimation::Mode::kOracle: return "oracle: the true parameters";
      case estimation::Mode::kDob: return "dob: disturbance-observer update";
      case estimation::Mode::kRls: return "rls: recursive-least-squares update";
      case estimation::Mode::kNeuro: break;
    }
    return est;
  }
  if (!p.snapshot) return "snapshot missed: estimates held";
  std::string out;
  auto add = [&out](const std::string& part) {
    if (!out.empty()) out += "; ";
    out += part;
  };
  if (p.batch_owner >= 0) {
    std::string t = std::string("offline_training[") + kNet[static_cast<std::size_t>(p.batch_owner)] + "]:";
    const char* kinds[3] = {"accumulate", "solve", "trial"};
    bool first = true;
    for (int i = 0; i < 3; ++i) {
      const unsigned n = p.units[static_cast<std::size_t>(i)];
      if (n == 0) continue;
      t += std::string(first ? " " : " + ") + kinds[i] + " x" + std::to_string(n);
      first = false;
    }
    add(t);
  }
  std::string online;
  std::string collecting;
  for (std::size_t i = 0; i < 3; ++i) {
    if (p.before[i] == kOnline && !p.reset[i]) {
      online += std::string(online.empty() ? "" : ", ") + kNet[i] + " " + std::to_string(p.trials[i]) + " trials";
    }
    // A network whose collection ends this tick starts its offline training in it (listed above).
    if (p.before[i] == kCollect && static_cast<int>(i) != p.batch_owner) collecting += std::string(collecting.empty() ? "" : ", ") + kNet[i];
    if (p.reset[i]) add(std::string("protection_reset[") + kNet[i] + "] -> nominal, collecting");
  }
  if (!online.empty()) add("online[" + online + "]");
  if (!collecting.empty()) add("collecting[" + collecting + "]");
  if (out.empty()) out = "awaiting offline training";
  return out;
}

std::uint64_t replay(const StreamConfig& cfg, const Stream& s, hal::StageProbe* probe,
                     const CountingProbe* counts, const ReplayOptions& opt,
                     const std::function<void(std::uint64_t, const TickPhase&)>& observer) {
  ReplayPort port;
  std::unique_ptr<app::FlightTask> fc;
  std::size_t episode = 0;
  std::uint64_t mismatches = 0;
  int max_trials = 4;
  std::uint64_t episode_tick = 0;
  const std::uint64_t n = s.ticks.size();
  for (std::uint64_t k = 0; k < n && k <= opt.last_tick; ++k) {
    const StreamTick& t = s.ticks[k];
    if (t.episode_start) {
      fc.reset();
      const app::FlightConfig fcfg = episode_config(cfg, s, episode++);
      max_trials = fcfg.estimators.lm.max_trials;
      fc = std::make_unique<app::FlightTask>(fcfg, port);
      episode_tick = 0;
    }
    const bool timed = k >= opt.first_tick;
    fc->set_stage_probe(timed ? probe : nullptr);
    port.load(s.frames.data() + t.first, t.count, 10'000u * episode_tick++);
    const Snap before = snap(*fc);
    if (timed && opt.before_step) opt.before_step();
    fc->step();
    if (port.digest() != s.command_digest[k]) ++mismatches;
    if (!timed) continue;
    const Snap after = snap(*fc);
    TickPhase ph;
    ph.estimator = fc->estimator().mode();
    ph.neuro = ph.estimator == estimation::Mode::kNeuro;
    ph.snapshot = after.missed == before.missed;
    ph.before = before.phase;
    ph.after = after.phase;
    ph.max_trials = max_trials;
    for (std::size_t i = 0; i < 3; ++i) {
      ph.trials[i] = static_cast<std::uint8_t>(after.trials[i] - before.trials[i]);
      ph.reset[i] = after.resets[i] != before.resets[i];
      if (before.phase[i] == kBatch || after.phase[i] == kBatch) ph.batch_owner = static_cast<int>(i);
    }
    if (counts != nullptr) {
      ph.units = {counts->entries[static_cast<std::size_t>(hal::Stage::kTrainAccumulate)],
                  counts->entries[static_cast<std::size_t>(hal::Stage::kTrainSolve)],
                  counts->entries[static_cast<std::size_t>(hal::Stage::kTrainTrial)]};
    }
    observer(k, ph);
  }
  return mismatches;
}

}  // namespace windhover::tools::wcet
