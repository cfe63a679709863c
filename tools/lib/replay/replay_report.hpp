// What windhover-replay prints: the refusal of a bad trace, the --parse-only counts, the
// replay's report (text or --json, with the image's comparison on --target), and the
// --plant-side file (the trace without the flight controller's own frames).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "tools/lib/replay/replay.hpp"

namespace windhover::tools {

class ImageTarget;
struct QemuOptions;

/// A trace that cannot be replayed: with json, {"match": false, "error", and the malformed
/// lines when t is given} on stdout; the message on stderr either way.
void print_bad_trace(bool json, const char* program, const std::string& message, const TraceFile* t);

/// --parse-only: the frame counts by kind and interface.
nlohmann::json to_json(const KindCounts& c);
nlohmann::json to_json(const CommandComparison& c);
/// The report as the JSON object windhover-replay --json prints.
nlohmann::json to_json(const ReplayReport& report);

nlohmann::json parse_only_json(const TraceFile& trace);
/// parse_only_json on one line of out (windhover-replay --parse-only --json).
void print_parse_only_json(std::FILE* out, const TraceFile& trace);
void print_parse_only(std::FILE* out, const std::string& path, const TraceFile& trace);

/// Writes the trace without the frames of the node node_id (the plant's side of the bus) as
/// path, through a partial file renamed when complete; kept counts the frames written.
bool write_plant_side(const TraceFile& trace, const std::string& path, std::uint8_t node_id, std::size_t& kept,
                      std::string& error);

/// Everything the replay's report shows.
struct ReplayOutcome {
  const std::string& path;
  const TraceFile& trace;
  bool header;                       ///< the trace had windhover-sim's header
  const std::string& trajectory;
  const std::string& estimator;
  const std::string& esc;
  std::uint64_t seed;
  double tolerance_radps;
  const std::string& target;         ///< host, cortex-m7, cortex-m4f
  const ReplayReport& report;        ///< the target's (the image's on an image target)
  const ReplayReport& host;          ///< the host's replay
  const QemuOptions* qemu;           ///< on an image target
  const ImageTarget* image;          ///< on an image target
  const CommandComparison* image_vs_host;  ///< on an image target
};

nlohmann::json replay_json(const ReplayOutcome& o);
/// replay_json on one line of out (windhover-replay --json).
void print_replay_json(std::FILE* out, const ReplayOutcome& o);
void print_replay(std::FILE* out, const ReplayOutcome& o);

}  // namespace windhover::tools
