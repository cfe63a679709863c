#!/usr/bin/env bash
# Host against microcontroller image on the same trace (docs/replay.md): for each estimator,
# windhover-sim records a flight (default scenario: helical lemniscate, payload step, seed 1;
# 15 s unless --duration is given) and windhover-replay --target replays the trace open loop
# through the flight image in QEMU and through the host's flight task. Prints one Markdown
# table row per estimator and target; the JSON reports stay in the output directory.
# usage: tools/scripts/replay/image_table.sh [OUTDIR] [windhover-sim flags]
#   ESTIMATORS="nominal neuro" (default: all five)
#   TARGETS="cortex-m7 cortex-m4f" (default cortex-m7; cortex-m4f needs
#   cmake --build --preset cortex-m4f)
set -euo pipefail
cd "$(dirname "$0")/../../.."
out="${1:-build/replay-image}"
shift || true
mkdir -p "$out"
bin="${BIN:-build/bin}"
echo "| target | estimator | RawCommands compared | equal to the recording | first divergence | largest difference | image = host replay | host = recording | QEMU wall time |"
echo "|---|---|---|---|---|---|---|---|---|"
for estimator in ${ESTIMATORS:-nominal neuro oracle dob rls}; do
  trace="$out/$estimator.log"
  # shellcheck disable=SC2068
  "$bin/windhover-sim" --estimator "$estimator" --duration 15 --trace "$trace" "$@" > /dev/null
  for target in ${TARGETS:-cortex-m7}; do
    rc=0
    "$bin/windhover-replay" --target "$target" --json "$trace" > "$out/$estimator-$target.json" 2> "$out/$estimator-$target.err" || rc=$?
    if [ "$rc" -ge 2 ]; then
      echo "windhover-replay --target $target $trace: exit $rc: $(cat "$out/$estimator-$target.err")" >&2
      exit "$rc"
    fi
    python3 - "$out/$estimator-$target.json" "$target" "$estimator" <<'PY'
import json, sys
j = json.load(open(sys.argv[1])); target, estimator = sys.argv[2], sys.argv[3]
d = j['first_divergence']
first = 'none' if d is None else f"tick {d['tick']} ({d['field']}, {d['replayed']['lsb'] - d['recorded']['lsb']:+d} LSB)"
h, ivh = j['host'], j['image_vs_host']
print(f"| {target} | {estimator} | {j['compared']} | {j['equal']} | {first} | {j['max_difference_lsb']} LSB "
      f"| {ivh['equal']} of {ivh['compared']} | {h['equal']} of {h['compared']} | {j['image']['wall_s']:.1f} s |")
PY
  done
done
