#!/usr/bin/env bash
# The paper's Figs. 6-20 (as docs/figures.md maps them) and the example scenario's figures,
# into OUTDIR (default docs/figures), from flights of windhover-sim driven by the scenario
# files in tools/scenarios/. Deterministic: the same build and packages give the same bytes.
#   tools/plot/paper_figures.sh [OUTDIR]
# Installs what is missing, builds windhover-sim if needed; progress goes to stderr.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="${1:-docs/figures}"
tools/setup-deps.sh
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target windhover-sim >&2
mkdir -p "$out"
# Figs. 14, 16, 19: the estimator figures (their own script, kept as it was).
tools/plot/figures.sh "$out"
# The onboard EKF through the payload step on real sensors (its own script, issue 22).
tools/plot/nav_figure.sh "$out"

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
sim=build/bin/windhover-sim
plot=tools/plot/plot_run.py
paper=tools/scenarios/paper

# fly NAME SCENARIO SIM-FLAGS...: writes $work/NAME.csv
fly() {
  local name="$1" scenario="$2"
  shift 2
  "$sim" --scenario "$scenario" "$@" --csv "$work/$name.csv" --json >"$work/$name.json"
}
mse() { "$py" -c 'import json, sys; print("%.3f" % json.load(open(sys.argv[1]))["mse_t"])' "$work/$1.json"; }

# Figs. 6-11: each trajectory's 3-D path under the payload step, nominal (PID) against neuro.
n=6
for traj in linear circular helical cyclic-helical lemniscate helical-lemniscate; do
  for est in nominal neuro; do fly "ps_${traj}_$est" "$paper/2-payload-step.toml" --trajectory "$traj" --estimator "$est"; done
  "$py" "$plot" compare "$out/fig$(printf %02d $n)_path_${traj}_payload_step.png" --what path3d \
    "nominal (MSE_T $(mse "ps_${traj}_nominal") m)=$work/ps_${traj}_nominal.csv" \
    "neuro (MSE_T $(mse "ps_${traj}_neuro") m)=$work/ps_${traj}_neuro.csv" \
    --title "Fig. $n: $traj, payload tripled at t = 4 s (34)"
  n=$((n + 1))
done
hl=helical-lemniscate
fly ps_${hl}_oracle "$paper/2-payload-step.toml" --estimator oracle
"$py" "$plot" compare "$out/fig12_error_payload_step.png" --what error \
  "nominal=$work/ps_${hl}_nominal.csv" "neuro=$work/ps_${hl}_neuro.csv" "oracle=$work/ps_${hl}_oracle.csv" \
  --title "Fig. 12: tracking error (24), helical lemniscate, payload step"
"$py" "$plot" compare "$out/fig13_xyz_payload_step.png" --what xyz \
  "nominal=$work/ps_${hl}_nominal.csv" "neuro=$work/ps_${hl}_neuro.csv" \
  --title "Fig. 13: x, y, z against the reference, helical lemniscate, payload step"

for est in nominal neuro oracle; do fly "pn_$est" "$paper/3-payload-sine.toml" --estimator "$est"; done
"$py" "$plot" compare "$out/fig15_error_payload_sine.png" --what error \
  "nominal=$work/pn_nominal.csv" "neuro=$work/pn_neuro.csv" "oracle=$work/pn_oracle.csv" \
  --title "Fig. 15: tracking error (24), helical lemniscate, sinusoidal payload (35)"

for est in nominal neuro oracle; do fly "ws_$est" "$paper/4-wind-step.toml" --estimator "$est"; done
"$py" "$plot" compare "$out/fig17_path_wind_step.png" --what path3d \
  "nominal (MSE_T $(mse ws_nominal) m)=$work/ws_nominal.csv" "neuro (MSE_T $(mse ws_neuro) m)=$work/ws_neuro.csv" \
  --title "Fig. 17: helical lemniscate, wind step at t = 4 s, seed 1"
"$py" "$plot" compare "$out/fig18_error_wind_step.png" --what error \
  "nominal=$work/ws_nominal.csv" "neuro=$work/ws_neuro.csv" "oracle=$work/ws_oracle.csv" \
  --title "Fig. 18: tracking error (24), helical lemniscate, wind step, seed 1"

fly wn_neuro "$paper/5-wind-sine.toml" --estimator neuro
"$py" "$plot" compare "$out/fig20_wind_sine.png" --what wind "neuro=$work/wn_neuro.csv" \
  --title "Fig. 20: wind disturbance estimates, sinusoidal wind (44), seed 1 (MSE_T $(mse wn_neuro) m)"

# The example: another vehicle on a user waypoint path, ramp payload, gust.
ex=tools/scenarios/examples/heavy-quad-survey.toml
for est in nominal neuro oracle; do fly "ex_$est" "$ex" --estimator "$est"; done
"$py" "$plot" compare "$out/example_path.png" --what path3d \
  "nominal (MSE_T $(mse ex_nominal) m)=$work/ex_nominal.csv" "neuro (MSE_T $(mse ex_neuro) m)=$work/ex_neuro.csv" \
  --title "heavy-quad-survey: 1.2 kg vehicle, waypoints, ramp payload, gust"
"$py" "$plot" compare "$out/example_error.png" --what error \
  "nominal=$work/ex_nominal.csv" "neuro=$work/ex_neuro.csv" "oracle=$work/ex_oracle.csv" \
  --title "heavy-quad-survey: tracking error (24)"
"$py" "$plot" run "$work/ex_neuro.csv" "$out/example_neuro" --kinds xyz,estimates,rotors \
  --title "heavy-quad-survey, neuro"
echo "figures written to $out" >&2
