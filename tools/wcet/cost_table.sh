#!/usr/bin/env bash
# The cost of each estimator in the slot (docs/timing.md, "Cost per estimator"): windhover-wcet
# on the host and on the Cortex-M7 image (QEMU) over the same default stream (helical
# lemniscate, payload step, wind step), for nominal, dob, rls and neuro; one JSON object per
# run in OUT_DIR (host-EST.json, cortex-m7-EST.json) and a Markdown table on stdout.
#   tools/wcet/cost_table.sh [OUT_DIR]    (default build/results/cost; needs build/bin/windhover-wcet)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${1:-$root/build/results/cost}"
wcet="$root/build/bin/windhover-wcet"
[ -x "$wcet" ] || { echo "cost_table.sh: $wcet missing (cmake --build --preset default --target windhover-wcet)" >&2; exit 2; }
mkdir -p "$out"
"$root/tools/wcet/build-image.sh" >/dev/null
estimators=(nominal dob rls neuro)
for est in "${estimators[@]}"; do
  "$wcet" --estimator "$est" --json >"$out/host-$est.json"
  "$wcet" --estimator "$est" --target cortex-m7 --json >"$out/cortex-m7-$est.json"
done
/usr/bin/python3 - "$out" "${estimators[@]}" <<'PY'
import json, os, sys
out, ests = sys.argv[1], sys.argv[2:]
print("| estimator | host median tick [µs] | host p99.9 [µs] | Cortex-M7 median tick [instructions] | Cortex-M7 worst tick [instructions] |")
print("|---|---:|---:|---:|---:|")
for e in ests:
    h = json.load(open(os.path.join(out, f"host-{e}.json")))
    t = json.load(open(os.path.join(out, f"cortex-m7-{e}.json")))
    row = f"| {e} | {h['median_us']:.2f} | {h['p999_us']:.2f} | {t['median_instructions']:,.0f} | {t['max_instructions']:,.0f} |"
    print(row.replace(",", " "))
PY
