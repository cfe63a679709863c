// windhover-wcet-image: the flight task (the same firmware library as the flight image) timed
// on the Cortex-M7 in QEMU. The host (windhover-wcet --target cortex-m7) writes a recorded
// sensor stream to a file; this program reads it through semihosting, replays it tick by tick
// into fresh flight tasks (one per episode) and writes one record per tick: the FPGAIO counter
// ticks of the whole step() and of every stage, the stage entries and what the estimators did.
// Run under -icount shift=7,sleep=off the counter advances 3.2 ticks per instruction, so the
// counts are instructions x 16 / 5 and repeat exactly from run to run.
//
// Command line (semihosting arg): "STREAM_FILE RECORD_FILE".
#include <array>
#include <cstdint>
#include <cstring>
#include <new>
#include <string_view>

#include "firmware/app/flight_task.hpp"
#include "firmware/can/dronecan.hpp"
#include "firmware/image/image_config.hpp"
#include "firmware/image/wcet_exchange.hpp"
#include "hal/stage_probe.hpp"
#include "hal/board/mps2/board.hpp"

namespace wb = windhover::board;
namespace wh = windhover::hal;
namespace wa = windhover::app;
namespace we = windhover::estimation;

namespace {

namespace sh = windhover::board::semihosting;

// ---- The stream --------------------------------------------------------------------------------
constexpr std::size_t kStreamCapacity = 3u << 20;
alignas(4) std::uint8_t g_stream[kStreamCapacity];

std::uint32_t word(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

/// The frames of one tick, served to the flight task.
class StreamPort final : public wh::CanPort {
 public:
  /// The tick's frames, received at now_us (the recording's clock: the tick in its episode).
  void load(const std::uint8_t* frames, std::uint32_t n, std::uint64_t now_us) noexcept {
    next_ = frames;
    left_ = n;
    now_us_ = now_us;
    digest_ = 0;
  }
  wh::SendStatus send(const wh::CanFrame& f) noexcept override {
    windhover::can::dronecan::RawCommand cmd;
    windhover::can::dronecan::TransferInfo info;
    if (windhover::can::dronecan::decode_raw_command(f, cmd, info) == windhover::can::dronecan::Status::kOk) {
      std::uint32_t h = 2166136261u;
      for (int i = 0; i < 4; ++i) h = (h ^ static_cast<std::uint8_t>(f.id >> (8 * i))) * 16777619u;
      for (std::uint8_t i = 0; i < f.len; ++i) h = (h ^ f.data[i]) * 16777619u;
      digest_ = h;
    }
    return wh::SendStatus::kOk;
  }
  bool receive(wh::ReceivedFrame& out) noexcept override {
    if (left_ == 0) return false;
    const std::uint32_t id = word(next_);
    out.frame.id = id & 0x1FFFFFFFu;
    out.frame.extended = (id & windhover::image::wcet::kExtendedBit) != 0;
    out.frame.remote = false;
    out.frame.error = false;
    out.frame.len = static_cast<std::uint8_t>(word(next_ + 4));
    std::memcpy(out.frame.data.data(), next_ + 8, 8);
    out.timestamp_us = now_us_;
    next_ += windhover::image::wcet::kStreamFrameBytes;
    --left_;
    return true;
  }
  [[nodiscard]] std::uint32_t digest() const noexcept { return digest_; }

 private:
  const std::uint8_t* next_ = nullptr;
  std::uint32_t left_ = 0;
  std::uint64_t now_us_ = 0;
  std::uint32_t digest_ = 0;
};

// ---- The probe: the FPGAIO counter at every stage boundary ---------------------------------------
class CounterProbe final : public wh::StageProbe {
 public:
  void begin_tick() noexcept override {
    stage.fill(0);
    entries.fill(0);
    current_ = -1;
    t0_ = wb::fpga_counter();
    last_ = t0_;
  }
  void enter(wh::Stage s) noexcept override {
    const std::uint32_t t = wb::fpga_counter();
    if (current_ >= 0) stage[static_cast<std::size_t>(current_)] += t - last_;
    last_ = t;
    current_ = static_cast<int>(s);
    ++entries[static_cast<std::size_t>(s)];
  }
  void end_tick() noexcept override {
    const std::uint32_t t = wb::fpga_counter();
    if (current_ >= 0) stage[static_cast<std::size_t>(current_)] += t - last_;
    total = t - t0_;
  }
  std::uint32_t total = 0;
  std::array<std::uint32_t, wh::kStageCount> stage{};
  std::array<std::uint8_t, wh::kStageCount> entries{};

 private:
  std::uint32_t t0_ = 0;
  std::uint32_t last_ = 0;
  int current_ = -1;
};

using windhover::image::wcet::TickRecord;
namespace wx = windhover::image::wcet;

// Static storage, objects built in place and never destroyed (a global with a destructor would
// register it with newlib's atexit, which reaches the heap).
alignas(wa::FlightTask) unsigned char g_task_storage[sizeof(wa::FlightTask)];
// The stream's flight configuration (its command line applied) and each episode's copy: static,
// not on the stack the tick's depth is measured against.
alignas(wa::FlightConfig) unsigned char g_base_storage[sizeof(wa::FlightConfig)];
alignas(wa::FlightConfig) unsigned char g_config_storage[sizeof(wa::FlightConfig)];
alignas(StreamPort) unsigned char g_port_storage[sizeof(StreamPort)];
alignas(CounterProbe) unsigned char g_probe_storage[sizeof(CounterProbe)];
constexpr std::size_t kRecordsPerWrite = 64;
TickRecord g_records[kRecordsPerWrite];

std::uint32_t resets(const we::EstimatorCounters& c) noexcept {
  return c.resets_non_finite + c.resets_divergence + c.resets_mu_limit;
}

struct Snap {
  std::uint8_t phase[3];
  std::uint32_t trials[3];
  std::uint32_t resets[3];
  std::uint64_t missed;
};

Snap snap(const wa::FlightTask& fc) noexcept {
  const we::EstimatorBank& b = fc.estimator().bank();
  Snap s{};
  s.phase[0] = static_cast<std::uint8_t>(b.mass().phase());
  s.phase[1] = static_cast<std::uint8_t>(b.dist_x().phase());
  s.phase[2] = static_cast<std::uint8_t>(b.dist_y().phase());
  s.trials[0] = b.mass().counters().online_trials;
  s.trials[1] = b.dist_x().counters().online_trials;
  s.trials[2] = b.dist_y().counters().online_trials;
  s.resets[0] = resets(b.mass().counters());
  s.resets[1] = resets(b.dist_x().counters());
  s.resets[2] = resets(b.dist_y().counters());
  s.missed = fc.counters().missed_snapshots;
  return s;
}

/// Counter ticks of 1600 straight-line instructions minus those of none: the host checks
/// that x 5 / 16 gives 1600 (the instruction/tick ratio of -icount shift=7).
std::uint32_t calibrate() noexcept {
  const std::uint32_t a0 = wb::fpga_counter();
  const std::uint32_t a1 = wb::fpga_counter();
  const std::uint32_t b0 = wb::fpga_counter();
  asm volatile(".rept 1600\n nop\n .endr\n" ::: "memory");
  const std::uint32_t b1 = wb::fpga_counter();
  return (b1 - b0) - (a1 - a0);
}

int fail(std::string_view what) noexcept {
  sh::write("windhover-wcet-image: ");
  sh::write(what);
  sh::write("\n");
  return 2;
}

}  // namespace

extern "C" int app_main() {
  // Arguments: two paths separated by a space.
  const char* stream_path = nullptr;
  const char* record_path = nullptr;
  if (!sh::command_line_paths(stream_path, record_path)) return fail("usage: STREAM_FILE RECORD_FILE");

  const std::int32_t in = sh::open(stream_path, sh::kOpenReadBinary);
  if (in < 0) return fail("cannot open the stream file");
  const std::int32_t len = sh::length(in);
  if (len < static_cast<std::int32_t>(wx::kStreamHeaderBytes) || static_cast<std::size_t>(len) > kStreamCapacity) return fail("stream file too large or short");
  if (!sh::read_all(in, g_stream, static_cast<std::uint32_t>(len))) return fail("cannot read the stream file");
  sh::close(in);
  if (std::memcmp(g_stream, wx::kStreamMagic, 4) != 0 || word(g_stream + 4) != wx::kStreamVersion) {
    return fail("not a stream file (or not its version)");
  }
  const auto traj = static_cast<windhover::trajectory::Kind>(word(g_stream + wx::kStreamTrajectory));
  const auto mode = static_cast<we::Mode>(word(g_stream + wx::kStreamEstimator));
  const std::uint32_t ticks = word(g_stream + wx::kStreamTicks);
  const std::uint32_t episodes = word(g_stream + wx::kStreamEpisodes);
  const auto sched = [](std::uint32_t v) noexcept { return static_cast<int>(v); };
  const int units_per_tick = sched(word(g_stream + wx::kStreamBatchUnitsPerTick));
  windhover::nn::BatchSchedule batch;
  batch.accumulate_rows = sched(word(g_stream + wx::kStreamAccumulateRows));
  batch.trial_rows = sched(word(g_stream + wx::kStreamTrialRows));
  batch.factor_macs = sched(word(g_stream + wx::kStreamFactorMacs));
  const int online_trials = sched(word(g_stream + wx::kStreamOnlineTrials));
  batch.tick_budget = static_cast<long>(word(g_stream + wx::kStreamTickBudget));
  const std::uint32_t config_bytes = word(g_stream + wx::kStreamConfigBytes);
  const std::uint8_t* p = g_stream + wx::kStreamHeaderBytes;
  const std::uint8_t* seeds = p;
  if (4u * static_cast<std::uint64_t>(episodes) + config_bytes + wx::kStreamHeaderBytes > static_cast<std::uint64_t>(len)) {
    return fail("stream file malformed");
  }
  p += 4u * episodes;
  // The flight configuration as windhover-pil gives it to the flight image (NavConfig included).
  wa::FlightConfig& base = *new (g_base_storage) wa::FlightConfig();
  {
    const std::string_view line(reinterpret_cast<const char*>(p), config_bytes);
    std::string_view bad;
    if (windhover::board::apply_command_line(line, base, bad) != windhover::board::ConfigStatus::kOk) {
      sh::write("windhover-wcet-image: bad configuration token '");
      sh::write(bad);
      sh::write("'\n");
      return 2;
    }
  }
  p += config_bytes;

  const std::int32_t out = sh::open(record_path, sh::kOpenWriteBinary);
  if (out < 0) return fail("cannot open the record file");
  // The probe's own cost: a tick with every stage entered once and no work between.
  CounterProbe& probe_cal = *new (g_probe_storage) CounterProbe();
  probe_cal.begin_tick();
  for (std::size_t i = 0; i < wh::kStageCount; ++i) probe_cal.enter(static_cast<wh::Stage>(i));
  probe_cal.end_tick();
  const std::uint32_t header[wx::kRecordHeaderWords] = {wx::kRecordMagic, wx::kRecordVersion, ticks, calibrate(),
                                                     probe_cal.total};
  if (!sh::write(out, header, sizeof header)) return fail("cannot write the record file");

  StreamPort& g_port = *new (g_port_storage) StreamPort();
  CounterProbe& g_probe = probe_cal;
  wa::FlightTask* fc = nullptr;
  std::uint32_t episode = 0;
  std::uint64_t episode_tick = 0;
  std::size_t n_rec = 0;
  for (std::uint32_t k = 0; k < ticks; ++k) {
    if (p + 8 > g_stream + len) return fail("stream file truncated");
    const std::uint32_t head = word(p);
    const std::uint32_t count = head & wx::kFrameCountMask;
    const std::uint32_t recorded_digest = word(p + 4);
    (void)recorded_digest;
    p += 8;
    if ((head & wx::kEpisodeStart) != 0) {
      if (fc != nullptr) fc->~FlightTask();
      wa::FlightConfig& cfg = *new (g_config_storage) wa::FlightConfig(base);
      cfg.trajectory = traj;
      cfg.estimator = mode;
      cfg.estimators.seed = word(seeds + 4u * (episode < episodes ? episode : 0));
      if (units_per_tick > 0) cfg.estimators.batch_units_per_tick = units_per_tick;
      cfg.estimators.batch_schedule = batch;
      cfg.estimators.online_trials_per_tick = online_trials;
      ++episode;
      fc = new (g_task_storage) wa::FlightTask(cfg, g_port);
      fc->set_stage_probe(&g_probe);
      episode_tick = 0;
    }
    if (fc == nullptr || p + wx::kStreamFrameBytes * count > g_stream + len) return fail("stream file malformed");
    g_port.load(p, count, 10'000u * episode_tick++);
    p += wx::kStreamFrameBytes * count;
    const Snap before = snap(*fc);
    fc->step();
    const Snap after = snap(*fc);
    TickRecord& r = g_records[n_rec++];
    r.total = g_probe.total;
    for (std::size_t i = 0; i < wh::kStageCount; ++i) {
      r.stage[i] = g_probe.stage[i];
      r.entries[i] = g_probe.entries[i];
    }
    for (std::size_t i = 0; i < 3; ++i) {
      r.before[i] = before.phase[i];
      r.after[i] = after.phase[i];
      r.trials[i] = static_cast<std::uint8_t>(after.trials[i] - before.trials[i]);
      r.reset[i] = after.resets[i] != before.resets[i] ? 1 : 0;
    }
    r.snapshot = after.missed == before.missed ? 1 : 0;
    r.neuro = mode == we::Mode::kNeuro ? 1 : 0;
    for (std::uint8_t& b : r.reserved) b = 0;
    r.digest = g_port.digest();
    if (n_rec == kRecordsPerWrite || k + 1 == ticks) {
      if (!sh::write(out, g_records, static_cast<std::uint32_t>(n_rec * sizeof(TickRecord)))) {
        return fail("cannot write the record file");
      }
      n_rec = 0;
    }
  }
  sh::close(out);
  return 0;
}
