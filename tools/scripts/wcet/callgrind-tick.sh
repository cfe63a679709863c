#!/usr/bin/env bash
# Host instruction counts of one tick, stage by stage, with valgrind's callgrind:
#   tools/scripts/wcet/callgrind-tick.sh TICK [windhover-wcet flags, e.g. --ticks 4500]
# Only tick TICK is instrumented (the stream is recorded and replayed up to it natively under
# valgrind); windhover-wcet dumps the counts at every stage boundary.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
tick="$1"; shift
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
valgrind --tool=callgrind --collect-atstart=no --instr-atstart=no --callgrind-out-file="$dir/cg.out" \
  "$root/build/bin/windhover-wcet" "$@" --callgrind-tick "$tick" 2>/dev/null
for f in "$dir"/cg.out.*; do
  stage="$(sed -n 's/^desc: Trigger: Client Request: stage://p' "$f" | head -1)"
  n="$(sed -n 's/^summary: //p; s/^totals: //p' "$f" | head -1)"
  [ -n "$stage" ] && echo "$stage ${n:-0}"
done | awk '{a[$1] += $2; t += $2} END {for (k in a) printf "%-18s %12d\n", k, a[k]; printf "%-18s %12d\n", "tick", t}' | sort
