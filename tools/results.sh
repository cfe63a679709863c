#!/usr/bin/env bash
# Regenerates docs/results.md and docs/figures/: flies the paper's campaign (the scenario files
# in tools/scenarios/paper/), the forward-only ESC variant and the example vehicle, draws the
# paper's Figs. 6-20 and the example's figures, times each estimator on the Cortex-M7 image
# (tools/scripts/wcet/cost_table.sh: QEMU, instruction counts), and writes the page from
# tools/results/results.md.in. Deterministic: running it twice leaves git status clean.
#   tools/results.sh [--jobs N]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=(--jobs "$(nproc)")
if [ "${1:-}" = "--jobs" ]; then jobs=(--jobs "$2"); fi
tools/setup-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target windhover-sim windhover-campaign windhover-wcet >&2
out=build/results
campaign=build/bin/windhover-campaign
"$campaign" "${jobs[@]}" --out "$out/paper" --stats >/dev/null
"$campaign" "${jobs[@]}" --experiments payload-step --esc forward-only --estimators nominal \
  --out "$out/forward-only" --stats >/dev/null
"$campaign" "${jobs[@]}" tools/scenarios/examples/heavy-quad-survey.toml --out "$out/example" --stats >/dev/null
/usr/bin/python3 tools/scripts/campaign/plant_mismatch.py "$campaign" "${jobs[@]}" >"$out/plant-mismatch.md"
/usr/bin/python3 tools/scripts/campaign/mismatch_phases.py build/bin/windhover-sim "${jobs[@]}" >"$out/mismatch-phases.md"
/usr/bin/python3 tools/scripts/campaign/takeoff_mismatch.py build/bin/windhover-sim "${jobs[@]}" >"$out/takeoff-mismatch.md"
/usr/bin/python3 tools/scripts/campaign/frame_loss.py build/bin/windhover-sim "${jobs[@]}" >"$out/frame-loss.md"
/usr/bin/python3 tools/scripts/campaign/sensors_table.py --bin build/bin "${jobs[@]}" >"$out/sensors.md"
tools/scripts/wcet/cost_table.sh "$out/cost" >/dev/null
tools/plot/paper_figures.sh docs/figures
/usr/bin/python3 tools/results/make_results.py tools/results/results.md.in docs/results.md "$out"
echo "docs/results.md: Tables 3-6 (payload-step, wind-step), the sine, undisturbed, forward-only and example tables; figures in docs/figures/" >&2
