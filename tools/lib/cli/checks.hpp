// The CLI11 checks of the programs' number and file-name flags (tools/lib/cli/checks.cpp), apart
// from the scenario flags so that programs that fly nothing (windhover-qformat,
// windhover-canbench) use them without the flight libraries.
#pragma once

#include "tools/lib/cli/cli_fwd.hpp"

#include <cstdint>

namespace windhover::tools {

/// A CLI11 check for a finite number in [lo, hi]: "not a number" for text that is none (NaN
/// included), "not in [lo, hi]" for one outside (infinities included).
CLI::Validator finite_range(double lo, double hi);

/// A CLI11 transform (it rewrites the text in decimal) for a whole number in [lo, hi] written in decimal digits: "not a whole
/// number" for anything else ("-1", "1e99", "0x10"), "not in [lo, hi]" for one outside (CLI11
/// alone would wrap "-1" to 2^64-1, clamp too large values and read "010" as octal).
CLI::Validator whole_number(std::uint64_t lo, std::uint64_t hi);

/// A CLI11 transform for a signed whole number in [lo, hi], written in decimal digits with an
/// optional '-': the same messages and the same "[lo, hi]" notation as whole_number (CLI11's own
/// Range says "[lo - hi]" and "Value x not in range").
CLI::Validator int_range(long long lo, long long hi);

/// A CLI11 check for a file name flag: refuses the empty string (which would otherwise mean "no
/// file" and silently skip the output or input the user asked for).
CLI::Validator file_name();

/// A CLI11 check for a SocketCAN interface name: 1 to 15 characters (IFNAMSIZ - 1), no '/' and
/// no white space, checked before any socket is opened.
CLI::Validator iface_name();

}  // namespace windhover::tools
