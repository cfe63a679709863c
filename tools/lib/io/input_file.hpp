// The one reader of every file a program takes (scenario, weights, trace, recorded flight,
// document, firmware image): a regular file only (a directory, FIFO or device is refused by
// name, so /dev/zero cannot be read forever), at most the size limit of its kind (docs/cli.md,
// "Input files"), so memory stays bounded whatever the content.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace windhover::tools {

/// What a file is to the program that reads it; each kind has its size limit.
enum class InputKind { kScenario, kWeights, kTrace, kFlightCsv, kDocument, kImage };

/// The size limit of a kind [bytes] (docs/cli.md lists them).
std::uint64_t input_size_limit(InputKind kind);

/// Checks that path is a regular file within the limit of its kind. False with "PATH: reason"
/// in error ("no such file", "is a directory", "is a device, not a regular file", "is
/// 12345678 bytes, more than the 1 MiB a scenario file may have").
bool check_input_file(const std::string& path, InputKind kind, std::string& error);

/// check_input_file, then the whole file into text (never more than the limit).
bool read_input_file(const std::string& path, InputKind kind, std::string& text, std::string& error);

/// Before a recursive parser (toml++) sees text: arrays and inline tables nested at most
/// max_depth deep, keys of at most max_dots dotted parts. False with "LINE:COLUMN: reason" in
/// error. Strings and comments are skipped; the check is conservative (it may count a
/// malformed file's brackets the parser would refuse anyway).
bool check_toml_nesting(std::string_view text, int max_depth, int max_dots, std::string& error);

/// A file a program was given, with the flag (or argument name) that named it.
struct NamedPath {
  std::string flag;  ///< "--csv", "TRACE"
  std::string path;  ///< empty: not given (skipped)
};

/// Every output path checked before any work starts: not empty, not a directory, its directory
/// writable (a temporary is created and removed), and not the same file as an input or as
/// another output: device and inode where the file exists, the resolved path otherwise, so
/// "./a", a hard link or a symbolic link to an input are caught. Special files (/dev/null,
/// /dev/stdout) are admitted as outputs. False with "FLAG PATH: reason" in error.
bool check_output_paths(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs,
                        std::string& error);

inline constexpr int kMaxTomlDepth = 32;
inline constexpr int kMaxTomlDottedKeys = 32;

}  // namespace windhover::tools
