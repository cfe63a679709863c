#!/usr/bin/env bash
# The real-time PIL run of docs/timing.md ("Real-time PIL"): the 15 s neuro payload step with
# the image in timer mode and the plant on the host's clock, against the lockstep PIL run of
# the same flight; its JSON in OUT/realtime.json, its ticks in OUT/ticks.csv and the figures
# FIGURES/realtime_latency.png, FIGURES/realtime_jitter.png (FIGURES: default OUT; the docs'
# are FIGURES=docs/figures). Prints the figures of docs/timing.md as one JSON object.
# usage: [FIGURES=DIR] tools/scripts/pil/realtime_run.sh [OUT (default build/realtime)] [extra windhover-pil flags]
set -euo pipefail
cd "$(dirname "$0")/../../.."
out=${1:-build/realtime}
shift || true
mkdir -p "$out"
"${PIL:-build/bin/windhover-pil}" --realtime --compare-lockstep --estimator neuro --payload step \
  --duration 15 --ticks-csv "$out/ticks.csv" --json "$@" >"$out/realtime.json"
period_ms=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["pil"]["realtime"]["period_s"] * 1e3)' "$out/realtime.json")
/usr/bin/python3 tools/scripts/pil/realtime_figures.py "$out/ticks.csv" "${FIGURES:-$out}/realtime" --period-ms "$period_ms"
python3 -c '
import json, sys
j = json.load(open(sys.argv[1])); p = j["pil"]; r = p["realtime"]; c = p["compare_lockstep"]
print(json.dumps({"ticks": r["ticks"], "ticks_on_time": r["ticks_on_time"], "late_commands": r["late_commands"],
  "late_at_plant": r["late_at_plant"], "missed_ticks": r["missed_ticks"], "late_plant_boundaries": r["late_plant_boundaries"],
  "command_latency_us": r["command_latency_us"], "dispatch_us": r["dispatch_us"],
  "interval_jitter_us": r["interval_jitter_us"], "drift_us": r["drift_us"], "learning": p["learning"],
  "mse_t": j["mse_t"], "lockstep_mse_t": c["lockstep"]["mse_t"], "mse_t_ratio": c["mse_t_ratio"],
  "differing_ticks": c["differing_ticks"], "first_differing_tick": c["first_differing_tick"],
  "wall_time_s": p["wall_time_s"]}, indent=1))' "$out/realtime.json"
