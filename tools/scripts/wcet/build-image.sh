#!/usr/bin/env bash
# Builds the Cortex-M7 timing image that windhover-wcet --target cortex-m7 runs in QEMU
# (firmware/image/wcet_image.cpp: the flight library on the board runtime hal/board/mps2) in
# the cortex-m7 preset's tree, configuring it first if needed:
#   tools/scripts/wcet/build-image.sh      -> build-cortex-m7/bin/windhover-wcet-image.elf
# (`cmake --build --preset cortex-m7`, which tools/test.sh runs, builds it too.)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
if [ ! -f build-cortex-m7/CMakeCache.txt ]; then
  # Without the compiler cache: the preset's image report needs the call-graph files that a
  # cache hit does not write.
  env -u CMAKE_CXX_COMPILER_LAUNCHER -u CMAKE_C_COMPILER_LAUNCHER cmake --preset cortex-m7 >/dev/null
fi
cmake --build --preset cortex-m7 --target windhover-wcet-image >&2
echo "$PWD/build-cortex-m7/bin/windhover-wcet-image.elf"
