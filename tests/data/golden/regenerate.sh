#!/usr/bin/env bash
# Regenerates the golden traces (run it when a change is MEANT to alter the firmware's
# commands, and commit the new traces with that change):
#
#   tests/data/golden/regenerate.sh [build/bin]
#
# Each trace is a windhover-sim --trace flight; its first line is the '# windhover-trace'
# header with the scenario, which windhover-replay reads. CTest's replay_golden_* tests replay
# each through the current firmware and fail on the first differing rotor command.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${1:-$here/../../../build/bin}"
sim="$bin/windhover-sim"
fly() {
  local name="$1"
  shift
  "$sim" "$@" --trace "$here/$name.log" --json > /dev/null
  echo "$name.log: $(head -n1 "$here/$name.log")"
}
# The three estimators, undisturbed (3 s; neuro 6 s: the networks collect for 2 s on the default
# rls bootstrap, the default period schedule trains them by 4.6 s and the last one's blend from
# the bootstrap ends 0.5 s later, then they learn online).
fly nominal --payload none --estimator nominal --duration 3
fly neuro --payload none --estimator neuro --duration 6
fly oracle --payload none --estimator oracle --duration 3
# The payload tripled at 4 s (34) and the wind step at 4 s, with the neural estimators.
fly payload-step --payload step --estimator neuro --duration 6
fly wind-step --payload none --wind step --estimator neuro --duration 6
