// A generated block inside a hand-written document: the text between a begin and an end marker
// line, checked against what a program generates (--check) or replaced by it (--update).
#pragma once

#include <cstddef>
#include <string>

namespace windhover::tools {

/// Reads a whole file; false with why ("is a directory", the OS's reason) when it cannot.
bool read_text_file(const std::string& path, std::string& text, std::string& why);

/// Finds the block between the lines holding begin and end: [body_begin, body_end) is the
/// text between the two marker lines. False when either marker is missing.
bool find_marked_block(const std::string& text, const char* begin, const char* end, std::size_t& body_begin,
                       std::size_t& body_end);

}  // namespace windhover::tools
