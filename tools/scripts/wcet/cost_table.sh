#!/usr/bin/env bash
# The cost of each estimator in the slot (docs/timing.md, "Cost per estimator"): windhover-wcet
# on the host and on the Cortex-M7 image (QEMU) over the same default stream (helical
# lemniscate, payload step, wind step), for nominal, dob, rls and neuro; one JSON object per
# run in OUT_DIR (host-EST.json, cortex-m7-EST.json), the Markdown table on stdout and in
# OUT_DIR/table.md, and the Cortex-M7 columns alone in OUT_DIR/counts.md (instruction counts
# repeat exactly, host times do not: docs/results.md includes counts.md, so tools/results.sh
# stays deterministic).
#   tools/scripts/wcet/cost_table.sh [OUT_DIR]    (default build/results/cost; needs build/bin/windhover-wcet)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
out="${1:-$root/build/results/cost}"
wcet="$root/build/bin/windhover-wcet"
[ -x "$wcet" ] || { echo "cost_table.sh: $wcet missing (cmake --build --preset default --target windhover-wcet)" >&2; exit 2; }
mkdir -p "$out"
"$root/tools/scripts/wcet/build-image.sh" >/dev/null
estimators=(nominal dob rls neuro)
for est in "${estimators[@]}"; do
  "$wcet" --estimator "$est" --json >"$out/host-$est.json"
  "$wcet" --estimator "$est" --target cortex-m7 --json >"$out/cortex-m7-$est.json"
done
/usr/bin/python3 - "$out" "${estimators[@]}" <<'PY'
import json, os, sys
out, ests = sys.argv[1], sys.argv[2:]
table = ["| estimator | host median tick [µs] | host p99.9 [µs] | Cortex-M7 median tick [instructions] | Cortex-M7 worst tick [instructions] |",
         "|---|---:|---:|---:|---:|"]
counts = ["| estimator | Cortex-M7 median tick [instructions] | Cortex-M7 worst tick [instructions] | worst tick's phase |",
          "|---|---:|---:|---|"]
for e in ests:
    h = json.load(open(os.path.join(out, f"host-{e}.json")))
    t = json.load(open(os.path.join(out, f"cortex-m7-{e}.json")))
    n = lambda x: f"{x:,.0f}".replace(",", " ")
    table.append(f"| {e} | {h['median_us']:.2f} | {h['p999_us']:.2f} | {n(t['median_instructions'])} | {n(t['max_instructions'])} |")
    counts.append(f"| {e} | {n(t['median_instructions'])} | {n(t['max_instructions'])} | {t['worst_phase']} |")
open(os.path.join(out, "table.md"), "w").write("\n".join(table) + "\n")
open(os.path.join(out, "counts.md"), "w").write("\n".join(counts) + "\n")
print("\n".join(table))
PY
