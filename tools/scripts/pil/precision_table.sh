#!/usr/bin/env bash
# Float against double (docs/cortex-m.md): the payload-step and wind-step flights of the
# default trajectory, nominal and neuro, flown by the float image on the Cortex-M4F
# (mps2-an386, cortex-m4f preset) in PIL against the host's double plant, each compared with
# windhover-sim's double flight of the same flags. Prints one JSON line per flight.
# usage: tools/scripts/pil/precision_table.sh [extra windhover-pil flags]
set -euo pipefail
cd "$(dirname "$0")/../../.."
image=build-cortex-m4f/bin/windhover-fw.elf
[ -f "$image" ] || { echo "build the float image first: cmake --preset cortex-m4f && cmake --build --preset cortex-m4f" >&2; exit 2; }
for disturbance in "--payload step --wind none" "--payload none --wind step"; do
  for estimator in nominal neuro; do
    # shellcheck disable=SC2086
    "${PIL:-build/bin/windhover-pil}" --board mps2-an386 --image "$image" $disturbance --estimator "$estimator" \
      --compare-sitl --json "$@" | python3 -c '
import json, sys
j = json.loads(sys.stdin.read()); c = j["pil"]["compare_sitl"]; s = c["sitl"]
print(json.dumps({"payload": j["payload"], "wind": j["wind"], "estimator": j["estimator"],
  "double": {k: s[k] for k in ("mse_t", "max_t")},
  "float": {k: j[k] for k in ("mse_t", "max_t")},
  "double_resets": c.get("sitl_estimator_resets"),
  "float_resets": j["pil"]["image_counters"]["estimator_resets"],
  "float_stack_used": j["pil"]["image_counters"]["stack_used"],
  "first_differing_tick": c["first_differing_tick"], "first_difference_lsb": c["first_difference_lsb"],
  "max_difference_lsb": c["max_difference_lsb"], "wall_time_s": j["pil"]["wall_time_s"]}))'
  done
done
