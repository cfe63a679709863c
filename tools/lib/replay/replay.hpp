// Offline replay of a CAN trace through the firmware's flight task (windhover-replay).
//
// The trace's plant side (sensor snapshots, truth pairs and any other frame not sent by the
// flight controller) is delivered to a real app::FlightTask through a hal::CanPort, tick by
// tick at the recorded ticks: tick k = round((t - t0) / Ts), t0 the first frame's time (or,
// TickSource::kSnapshot, the count of snapshot openings before the frame). Before
// step k the task receives every input frame of ticks <= k, in file order, as a bus would
// deliver them, so missing, repeated, reordered or corrupt frames meet the same E2E receivers
// (CRC, alive counter, set assembly) as on a live bus. Each RawCommand the task sends at tick
// k is compared with the ones the trace recorded at tick k from the same node: transfer ID,
// priority, count and every command value (bit-exact, or within a tolerance in rad/s).
//
// The replay steps ticks first..last, last = the last tick with a recorded output of the
// node (RawCommand or NodeStatus): the in-process runner publishes a final snapshot that no
// control step answers, and a trace cut short ends where its outputs end.
#pragma once

#include <cstddef>
#include <cstdint>
#include <istream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/flight_task.hpp"
#include "tools/lib/io/candump_log.hpp"

namespace windhover::estimation {
class EstimatorBank;
}

namespace windhover::tools {

/// One record of a trace and the 1-based line it came from.
struct TraceRecord {
  CandumpRecord rec;
  std::size_t line = 0;
};

/// A whole candump file, read once: the records, the comments, every malformed line.
struct TraceFile {
  std::string name;                   ///< for messages (the path)
  std::vector<TraceRecord> records;
  std::vector<std::string> comments;  ///< comment lines, '#' removed
  std::vector<CandumpError> errors;   ///< the first kMaxErrors malformed lines
  std::size_t error_count = 0;        ///< all malformed lines
  std::optional<CandumpError> cut;    ///< the last line had no newline (the log was cut)
  std::size_t lines = 0;
  static constexpr std::size_t kMaxErrors = 100;
  /// "NAME:LINE:COLUMN: status: reason" of an error.
  [[nodiscard]] std::string locate(const CandumpError& e) const;
};

TraceFile read_trace(std::istream& is, std::string name);
/// false and error set when the file cannot be opened.
bool read_trace_file(const std::string& path, TraceFile& out, std::string& error);

struct KindCounts {
  std::uint64_t standard = 0;  ///< classic 11-bit data frames
  std::uint64_t extended = 0;  ///< classic 29-bit data frames
  std::uint64_t remote = 0;    ///< remote frames (either ID length)
  std::uint64_t error = 0;     ///< error frames
  std::uint64_t fd = 0;        ///< CAN FD frames
  [[nodiscard]] std::uint64_t total() const noexcept { return standard + extended + remote + error + fd; }
};
struct TraceCounts {
  KindCounts all;
  std::map<std::string, KindCounts> by_iface;
};
TraceCounts count_frames(const TraceFile& trace);

/// How a frame's tick is found.
enum class TickSource : std::uint8_t {
  kTime,      ///< round((t - t0) / Ts): the recorded time (in-process and real-time traces)
  kSnapshot,  ///< each sensor snapshot's first frame (0x100) opens the next tick: traces whose
              ///< timestamps are not on the 10 ms grid (a lockstep flight recorded on vcan)
};

struct ReplayOptions {
  TickSource ticks = TickSource::kTime;
  std::string iface;  ///< empty: the interface of the first sensor frame (else of the first frame)
  double from_s = 0.0;  ///< compare commands with from_s <= t <= to_s (trace time from t0)
  double to_s = std::numeric_limits<double>::infinity();
  double tolerance_radps = 0.0;  ///< 0: bit-exact; else |recorded - replayed| <= tolerance
  std::size_t max_listed = 100;  ///< refused frames listed one by one (all are counted)
  bool keep_commands = false;    ///< keep every replayed RawCommand (ReplayReport::commands)
};

/// One compared field that differed (or a frame present on one side only: field "frame").
struct Divergence {
  std::uint64_t tick = 0;
  double t_s = 0.0;
  std::size_t line = 0;  ///< trace line of the recorded frame; 0 when none was recorded
  std::uint32_t frame_id = 0;
  std::string field;     ///< cmd[0..3], transfer_id, priority, count, frame
  bool recorded_present = true;
  bool replayed_present = true;
  std::int64_t recorded_lsb = 0;
  std::int64_t replayed_lsb = 0;
  double recorded_value = 0.0;  ///< physical value (cmd: rotor speed [rad/s])
  double replayed_value = 0.0;
  std::string unit;             ///< "rad/s" for commands, "" for counters
};

/// A RawCommand frame a replay produced, with its tick.
struct TickFrame {
  std::uint64_t tick = 0;
  hal::CanFrame frame;
};

struct RefusedFrame {
  std::size_t line = 0;
  std::uint64_t tick = 0;
  std::uint32_t id = 0;
  std::string reason;  ///< bad_crc, repeated, wrong_sequence, bad_dlc, malformed
};

struct ReplayReport {
  std::string iface;
  std::uint64_t ticks = 0;             ///< control steps run
  std::uint64_t first_tick = 0, last_tick = 0;
  std::uint64_t frames = 0;            ///< frames delivered to the flight task
  std::uint64_t recorded_commands = 0; ///< RawCommands of the node in the trace (replayed ticks)
  std::uint64_t replayed_commands = 0; ///< RawCommands the task sent
  std::uint64_t compared = 0;          ///< command frames compared (inside the window)
  std::uint64_t equal = 0;
  std::uint64_t divergent = 0;         ///< differing, missing or extra command frames
  std::optional<Divergence> first_divergence;
  std::int64_t max_difference_lsb = 0; ///< largest |recorded - replayed| of a command value
  std::vector<TickFrame> commands;     ///< the replayed RawCommands (options.keep_commands)
  // Frames not replayed.
  std::uint64_t skipped_fd = 0;
  std::uint64_t skipped_other_iface = 0;
  std::uint64_t recorded_outputs = 0;  ///< the node's own frames (compared or counted, not fed)
  std::uint64_t after_last_tick = 0;   ///< input frames after the last stepped tick
  // Anomalies, as the receivers saw them.
  std::uint64_t refused_total = 0;
  std::map<std::string, std::uint64_t> refused_by_reason;
  std::vector<RefusedFrame> refused;   ///< the first max_listed
  std::uint64_t foreign_frames = 0;    ///< frames the task does not use (other IDs, error frames)
  std::uint64_t timestamps_backwards = 0;  ///< frames stamped before the one before them
  std::uint64_t incomplete_snapshots = 0;
  std::uint64_t lost_frames = 0;       ///< counter gaps the receivers accepted
  std::uint64_t overwritten_snapshots = 0;  ///< sensor sets replaced before the flight task took them
  app::FlightCounters fc{};
  double wall_s = 0.0;
  [[nodiscard]] bool match() const noexcept { return divergent == 0 && compared > 0; }
};

/// Called once before the first step (e.g. to load estimator weights); false aborts with error.
using TaskSetup = bool (*)(app::FlightTask& task, void* context, std::string& error);

/// What a replay drives, one control step per tick: the host's flight task (replay_trace) or
/// the flight image on an emulated microcontroller (tools/lib/replay/image_target.hpp).
class ReplayTarget {
 public:
  ReplayTarget() = default;
  ReplayTarget(const ReplayTarget&) = delete;
  ReplayTarget& operator=(const ReplayTarget&) = delete;
  virtual ~ReplayTarget() = default;
  /// Called once before the first tick.
  virtual bool start(std::string& error) = 0;
  /// Delivers in (in order, as a bus would), runs one control step; sent: what the step sent.
  virtual bool step(const std::vector<hal::ReceivedFrame>& in, std::vector<hal::CanFrame>& sent,
                    std::string& error) = 0;
  /// After the last tick: the flight task's counters.
  virtual bool finish(app::FlightCounters& counters, std::string& error) = 0;
};

/// Replays trace through a flight task of config on the host. error set (and nullopt) when
/// there is nothing to replay: no frame on the interface, or no recorded output of
/// config.node_id.
std::optional<ReplayReport> replay_trace(const TraceFile& trace, const app::FlightConfig& config,
                                         const ReplayOptions& options, std::string& error,
                                         TaskSetup setup = nullptr, void* setup_context = nullptr);
/// The same replay through another target; error set (and nullopt) also when the target fails.
std::optional<ReplayReport> replay_trace(const TraceFile& trace, const app::FlightConfig& config,
                                         const ReplayOptions& options, ReplayTarget& target,
                                         std::string& error);

/// Two replays' RawCommands compared tick by tick (e.g. the image's against the host's).
struct CommandComparison {
  std::uint64_t compared = 0;  ///< command frames of a
  std::uint64_t equal = 0;
  std::uint64_t divergent = 0; ///< differing frames, and frames on one side only
  std::int64_t max_difference_lsb = 0;
  std::optional<Divergence> first_divergence;  ///< "recorded" = a, "replayed" = b
};
CommandComparison compare_commands(const std::vector<TickFrame>& a, const std::vector<TickFrame>& b,
                                   double omega_max_radps, double tolerance_radps);

/// A RawCommand or NodeStatus sent by node_id (the flight controller's own frames).
[[nodiscard]] bool is_node_output(const CandumpRecord& record, std::uint8_t node_id);

/// "tick 150 (t = 1.500000 s, line 1651): 0x0804060A cmd[2]: recorded ..., replayed ..."
std::string describe(const Divergence& d);
/// "0x0804060A": a frame ID as the reports write it.
std::string hex32(std::uint32_t v);

}  // namespace windhover::tools
