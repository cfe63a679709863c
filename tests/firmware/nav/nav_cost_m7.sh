#!/bin/sh
# Cortex-M7 instruction counts of the EKF's stages (docs/estimator.md, "Cost"):
#   tests/firmware/nav/nav_cost_m7.sh [BUILD_DIR]   (default build-cortex-m7)
# after `cmake --preset cortex-m7 && cmake --build --preset cortex-m7 --target windhover-nav-cost-probe`.
# Runs the probe image in QEMU (mps2-an500, -icount shift=7: instructions = FPGAIO ticks x 5/16)
# and prints instructions per call: the mean over the calls and the costliest one.
set -eu
build=${1:-build-cortex-m7}
elf=$build/bin/windhover-nav-cost-probe.elf
[ -f "$elf" ] || { echo "nav_cost_m7.sh: $elf not built" >&2; exit 1; }
command -v qemu-system-arm >/dev/null || { echo "nav_cost_m7.sh: qemu-system-arm not found" >&2; exit 1; }
out=$(timeout 600 qemu-system-arm -M mps2-an500 -nographic -monitor none -serial none \
  -icount shift=7,sleep=off -semihosting-config enable=on,target=native -kernel "$elf" 2>&1)
printf '| stage | Cortex-M7 instructions per call (mean) | worst call |\n|---|---|---|\n'
printf '%s\n' "$out" | awk 'NF >= 4 && $2 > 0 { printf "| %s | %d | %d |\n", $1, $3 * 5 / 16 / $2, $4 * 5 / 16 }'
