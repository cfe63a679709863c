// Where the programs that run a firmware image in QEMU (windhover-pil, windhover-replay
// --target, windhover-wcet --target) find it when --image is not given, and the check that a
// given path is an image at all. One rule for all of them: the image the cortex-m7 (or
// cortex-m4f) preset builds, in build-cortex-m7/bin/ beside the program's own build tree
// (build/bin/windhover-pil -> build-cortex-m7/bin/windhover-fw.elf).
#pragma once

#include <string>
#include <string_view>

namespace windhover::tools {

enum class ImageKind {
  kFlight,  ///< windhover-fw.elf: the flight image (pil, replay)
  kTiming,  ///< windhover-wcet-image.elf: the timing image (wcet)
};

/// The preset's image for a target ("cortex-m7" or "cortex-m4f") beside this program's build
/// tree; empty when the program's own path cannot be read.
std::string default_image_path(std::string_view target, ImageKind kind);

/// Empty when path names a regular file that starts as an ELF file does; else why not, one
/// line ("no such image (build it: cmake --build --preset cortex-m7)", "not an ELF file").
std::string image_problem(const std::string& path, std::string_view target);

}  // namespace windhover::tools
