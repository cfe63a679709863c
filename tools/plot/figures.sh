#!/usr/bin/env bash
# The estimator figures of issue 4 (the paper's Figs. 14, 16 and 19): fly the helical
# lemniscate with the neuro estimator under the payload step (34), the payload sine (35) and
# the wind step (section 4.3.1), then plot estimate against truth from each flight's CSV.
#   tools/plot/figures.sh [OUTDIR]     (default docs/figures)
# Installs what is missing, builds windhover-sim if needed; progress goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-docs/figures}"
tools/setup-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target windhover-sim >&2
mkdir -p "$out"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

py=/usr/bin/python3  # Debian's, with python3-matplotlib (a pyenv python3 on PATH has none)
sim=build/bin/windhover-sim
plot=tools/plot/plot_estimates.py
common=(--trajectory helical-lemniscate --estimator neuro --seed 1 --duration 15)

# fly NAME SIM-FLAGS...: writes $work/NAME.csv, prints MSE_T [m] of the flight.
fly() {
  local name="$1"
  shift
  "$sim" "${common[@]}" "$@" --csv "$work/$name.csv" --json >"$work/$name.json"
  "$py" -c 'import json, sys; print("%.3f" % json.load(open(sys.argv[1]))["mse_t"])' "$work/$name.json"
}

mse=$(fly payload_step --payload step --wind none)
"$py" "$plot" mass "$work/payload_step.csv" "$out/fig14_mass_step.png" \
  --title "Fig. 14: payload tripled at t = 4 s (34), helical lemniscate, neuro (MSE_T $mse m)"
mse=$(fly payload_sine --payload sine --wind none)
"$py" "$plot" mass "$work/payload_sine.csv" "$out/fig16_mass_sine.png" \
  --title "Fig. 16: sinusoidal payload (35), helical lemniscate, neuro (MSE_T $mse m)"
mse=$(fly wind_step --payload none --wind step)
"$py" "$plot" wind "$work/wind_step.csv" "$out/fig19_wind_step.png" \
  --title "Fig. 19: wind step at t = 4 s, seed 1, helical lemniscate, neuro (MSE_T $mse m)"
echo "figures written to $out: fig14_mass_step.png fig16_mass_sine.png fig19_wind_step.png" >&2
