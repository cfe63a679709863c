// One tick of the timing stream under callgrind (windhover-wcet --callgrind-tick K,
// tools/scripts/wcet/callgrind-tick.sh): instrumentation on for that tick only, one dump per stage
// (the dumps' totals are its instructions).
#pragma once

#include <cstdint>
#include <string>

#include "tools/lib/timing/stream.hpp"

namespace windhover::tools::wcet {

/// Replays tick k of the stream with callgrind's instrumentation on; returns the tick's phase.
std::string callgrind_tick(const StreamConfig& scfg, const Stream& stream, std::uint64_t k);

}  // namespace windhover::tools::wcet
