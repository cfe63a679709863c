// The scenario header of a windhover trace: one comment line that `windhover-sim --trace`
// writes first, so a trace says which firmware configuration produced its commands.
//
//   # windhover-trace v3 trajectory=helical-lemniscate payload=step wind=none estimator=nominal esc=reversible seed=1 duration=15 mass-handover=on schedule=period bootstrap=rls
//
// Older headers are read as what they were written under: v1 (before the learning's schedule
// and the mass hand-over were recorded) as schedule=coarse, mass-handover=off, bootstrap=none;
// v2 (before the bootstrap was) as bootstrap=none.
//
// canplayer skips it (every line not starting with '(' is a comment to canplayer, if shorter
// than its 400-byte buffer; this one is about 185). python-can 4.1's reader does not skip
// comments: strip them first (`grep -v '^#'`).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "tools/lib/scenario/scenario.hpp"
#include "tools/lib/cli/scenario_cli.hpp"

namespace windhover::tools {

inline constexpr std::string_view kTraceHeaderTag = "windhover-trace";
inline constexpr std::string_view kTraceHeaderVersion = "v3";
inline constexpr std::string_view kTraceHeaderVersion2 = "v2";
inline constexpr std::string_view kTraceHeaderVersion1 = "v1";

/// The header text (without "# "), for CandumpWriter::write_comment.
std::string trace_header(const Scenario& scenario);

/// Finds the header among a trace's comments and fills flags from it (keys not given keep
/// their value). false with error set when a header is present but malformed (unknown
/// version or key, a value the scenario flags would refuse); found says whether one was seen.
bool read_trace_header(const std::vector<std::string>& comments, ScenarioFlags& flags, bool& found,
                       std::string& error);

}  // namespace windhover::tools
