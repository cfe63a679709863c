#!/usr/bin/env bash
# The onboard EKF's estimate against the plant's truth through the paper's payload step on the
# gnss sensor profile (issue 22): height, vertical velocity with the GNSS fixes, roll and pitch,
# from one windhover-navlog flight (helical lemniscate, neuro, seed 1).
#   tools/plot/nav_figure.sh [OUTDIR]     (default docs/figures)
# Installs what is missing, builds windhover-navlog if needed; progress goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-docs/figures}"
tools/setup-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target windhover-navlog >&2
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3  # Debian's, with python3-matplotlib
build/bin/windhover-navlog --scenario tools/scenarios/paper/2-payload-step.toml --sensors gnss \
  --estimator neuro --trajectory helical-lemniscate --seed 1 --csv "$work/nav.csv" >"$work/nav.txt"
"$py" tools/plot/plot_nav.py "$work/nav.csv" "$out/ekf_payload_step_gnss.png" \
  --title "EKF against the truth, payload step (34), helical lemniscate, neuro, --sensors gnss, seed 1"
echo "figure written to $out: ekf_payload_step_gnss.png" >&2
