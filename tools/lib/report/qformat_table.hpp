// The Markdown table of the Q formats and saturating integer conversions of firmware/math
// (windhover-qformat, docs/fixed-point.md). Every number is computed from the types' constexpr
// traits or by calling the conversion itself, so the document cannot drift from the code.
#pragma once

#include <string>

namespace windhover::tools {

/// The whole table, Markdown.
std::string qformat_table();

}  // namespace windhover::tools
