#!/bin/sh
# Host instruction counts of the EKF's stages (docs/estimator.md, "Cost"):
#   tests/firmware/nav/nav_cost.sh [BUILD_DIR]      (default build; needs valgrind)
# Runs windhover_nav_cost under callgrind once per stage, instrumentation on around the
# measured calls only, and prints instructions per call.
set -eu
build=${1:-build}
bin=$build/bin/windhover_nav_cost
[ -x "$bin" ] || { echo "nav_cost.sh: $bin not built (cmake --build --preset default --target windhover_nav_cost)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
calls=200
printf '| stage | host instructions per call |\n|---|---|\n'
for stage in predict-output predict predict-h0 period-gnss period-mocap gnss mocap baro mag; do
  valgrind --tool=callgrind --instr-atstart=no --callgrind-out-file="$out/$stage.out" "$bin" "$stage" >/dev/null 2>&1
  ir=$(grep -m1 '^totals:' "$out/$stage.out" | awk '{print $2}')
  printf '| %s | %d |\n' "$stage" $((ir / calls))
done
