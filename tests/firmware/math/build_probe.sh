#!/usr/bin/env bash
# Builds windhover-elementary-probe in a firmware preset's tree (cortex-m7 or cortex-m4f),
# configuring it first when needed:
#   tests/firmware/math/build_probe.sh cortex-m7   -> build-cortex-m7/bin/windhover-elementary-probe.elf
set -euo pipefail
preset="${1:-cortex-m7}"
cd "$(dirname "${BASH_SOURCE[0]}")/../../.."
if [ ! -f "build-$preset/CMakeCache.txt" ]; then
  env -u CMAKE_CXX_COMPILER_LAUNCHER -u CMAKE_C_COMPILER_LAUNCHER cmake --preset "$preset" >/dev/null
fi
cmake --build --preset "$preset" --target windhover-elementary-probe >&2
echo "$PWD/build-$preset/bin/windhover-elementary-probe.elf"
