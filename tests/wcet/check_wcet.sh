#!/usr/bin/env bash
# windhover-wcet checks (CTest):
#   check_wcet.sh host-json WCET                  the host JSON has exactly the issue's keys
#   check_wcet.sh host-sensors WCET PROFILE       a sensor profile's stream replays on the host
#   check_wcet.sh repeatable WCET IMAGE           two cortex-m7 runs give identical counts
#   check_wcet.sh budget WCET IMAGE ESTIMATOR N [FLAGS...]   every phase of every tick within N
#                                                 instructions (FLAGS: more windhover-wcet flags)
#   check_wcet.sh latency WCET IMAGE ESTIMATOR N [FLAGS...]  every tick's rotor command within N
#                                                 instructions of the tick's start
#   check_wcet.sh commands WCET IMAGE [FLAGS...]  every rotor command of the image's stream equal
#                                                 to the host's, bit for bit (docs/floating-point.md)
#   check_wcet.sh sensors WCET IMAGE PROFILE PERIOD LATENCY   --sensors PROFILE (neuro, the default
#                                                 schedule): worst period and command latency within
#                                                 the bounds, the EKF's stages and the training run
set -euo pipefail
mode="$1"; wcet="$2"
case "$mode" in
  host-json)
    "$wcet" --ticks 3000 --rt-priority 0 --cpu -1 --json | python3 -c '
import json, sys
j = json.load(sys.stdin)
want = {"target","ticks","min_us","median_us","p99_us","p999_us","max_us","worst_tick","worst_phase","stages","command_latency"}
assert set(j) == want, sorted(set(j) ^ want)
assert j["target"] == "host" and j["ticks"] >= 3000, j["ticks"]
for name in ("decode","mass_forward","dist_x_learn","train_accumulate","train_solve","train_trial","position_law","attitude","mixer","encode"):
    s = j["stages"][name]
    assert s["ticks"] > 0 and s["max_us"] >= s["p999_us"] >= s["median_us"] > 0, (name, s)
assert j["max_us"] >= j["p999_us"] >= j["p99_us"] >= j["median_us"] >= j["min_us"] > 0
lat = j["command_latency"]
assert j["max_us"] >= lat["max_us"] >= lat["median_us"] > 0, lat
print("host JSON ok:", j["ticks"], "ticks, worst", j["max_us"], "us:", j["worst_phase"])
' ;;
  host-sensors)
    # The host's replay of a sensor profile's stream: every rotor command equal to the
    # recording's (the tool exits 1 otherwise), the EKF's stages timed.
    profile="$3"
    "$wcet" --sensors "$profile" --ticks 1500 --rt-priority 0 --cpu -1 --json | python3 -c '
import json, sys
j = json.load(sys.stdin)
# The sensors of the profile (sitl/sensors/sensor_params.hpp): mocap alone, or GNSS, baro and mag.
fused = {"gnss": ("nav_fuse_gnss", "nav_fuse_baro", "nav_fuse_mag", "nav_aiding_decode"), "mocap": ("nav_fuse_mocap",)}[sys.argv[1]]
for name in ("nav_predict_output", "nav_predict", "nav_output") + fused:
    s = j["stages"][name]
    assert s["ticks"] > 0 and s["max_us"] >= s["median_us"] > 0, (name, s)
assert j["stages"]["nav_predict"]["ticks"] >= 0.95 * j["ticks"]
print("host", sys.argv[1], "ok:", j["ticks"], "ticks, command latency max", j["command_latency"]["max_us"], "us")
' "$profile" ;;
  repeatable)
    image="$3"
    a="$("$wcet" --target cortex-m7 --image "$image" --json)"
    b="$("$wcet" --target cortex-m7 --image "$image" --json)"
    python3 - "$a" "$b" <<'PY'
import json, sys
a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2])
want = {"target","sensors","ticks","median_instructions","max_instructions","worst_tick","worst_phase","stages","phases","estimate_us_at_480mhz","command_latency"}
assert set(a) == want, sorted(set(a) ^ want)
assert set(a["estimate_us_at_480mhz"]) == {"cpi_1", "cpi_2"}
assert a["max_instructions"] > 0 and a["ticks"] >= 4500
assert a["max_instructions"] >= a["command_latency"]["max_instructions"] > 0
if a != b:
    for k in a:
        if a[k] != b[k]: print("differs:", k, a[k], b[k])
    sys.exit(1)
print("two runs identical:", a["ticks"], "ticks, max", a["max_instructions"], "instructions at tick", a["worst_tick"])
PY
    ;;
  budget)
    image="$3"; estimator="$4"; budget="$5"; shift 5
    "$wcet" --target cortex-m7 --image "$image" --estimator "$estimator" --budget "$budget" "$@" ;;
  latency)
    image="$3"; estimator="$4"; budget="$5"; shift 5
    "$wcet" --target cortex-m7 --image "$image" --estimator "$estimator" --latency-budget "$budget" "$@" ;;
  default)
    # windhover-wcet --target cortex-m7 --json with no schedule flag: the worst period and the
    # worst command latency within the bounds, the training stages run in the stream.
    image="$3"; period_max="$4"; latency_max="$5"
    out="$("$wcet" --target cortex-m7 --image "$image" --json)"
    python3 - "$out" "$period_max" "$latency_max" <<'PY'
import json, sys
j = json.loads(sys.argv[1])
period_max, latency_max = float(sys.argv[2]), float(sys.argv[3])
worst, latency = j["max_instructions"], j["command_latency"]["max_instructions"]
print(f"worst period {worst:.0f} instructions (tick {j['worst_tick']}: {j['worst_phase']}), "
      f"worst command latency {latency:.0f}, over {j['ticks']} ticks")
for stage in ("train_accumulate", "train_solve", "train_trial", "mass_learn", "dist_x_learn", "dist_y_learn"):
    assert j["stages"][stage]["ticks"] > 0, f"{stage} never ran: the bound would be an idle one"
# The stream forces every estimator phase (docs/timing.md, "The stream"): a phase that never
# ran is a path the bound does not cover.
for phase in ("collecting", "offline_training_accumulate", "offline_training_solve", "online",
              "online_all_mu_trials", "protection_reset", "snapshot_missed_held"):
    assert j["phases"][phase]["ticks"] > 0, f"phase {phase} never ran in the stream"
assert worst <= period_max, f"worst period {worst:.0f} > {period_max:.0f}"
assert latency <= latency_max, f"worst command latency {latency:.0f} > {latency_max:.0f}"
PY
    ;;
  sensors)
    # windhover-wcet --target cortex-m7 --json --sensors PROFILE: the stream of the profile's
    # sensor messages, the flight task on its EKF and the three networks.
    image="$3"; profile="$4"; period_max="$5"; latency_max="$6"
    out="$("$wcet" --target cortex-m7 --image "$image" --sensors "$profile" --json)"
    python3 - "$out" "$profile" "$period_max" "$latency_max" <<'PY'
import json, sys
j = json.loads(sys.argv[1])
profile, period_max, latency_max = sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
worst, latency = j["max_instructions"], j["command_latency"]["max_instructions"]
st = j["stages"]
print(f"{profile}: worst period {worst:.0f} instructions (tick {j['worst_tick']}: {j['worst_phase']}), "
      f"worst command latency {latency:.0f} (tick {j['command_latency']['worst_tick']}), over {j['ticks']} ticks")
for name in sorted(s for s in st if s.startswith("nav_")):
    print(f"  {name}: {st[name]['ticks']} ticks, median {st[name]['median_instructions']:.0f}, "
          f"max {st[name]['max_instructions']:.0f}")
assert j["sensors"] == profile, j["sensors"]
# The profile's sensors (sitl/sensors/sensor_params.hpp): mocap alone, or GNSS, baro and mag.
fused = {"gnss": ("nav_fuse_gnss", "nav_fuse_baro", "nav_fuse_mag", "nav_aiding_decode"), "mocap": ("nav_fuse_mocap",)}[profile]
aiding = fused[0]
for stage in ("nav_predict_output", "nav_predict", "nav_output") + fused + ("train_accumulate", "train_solve", "train_trial", "mass_learn", "dist_x_learn", "dist_y_learn"):
    assert st[stage]["ticks"] > 0, f"{stage} never ran: the bound would not cover it"
# The EKF runs every period and fuses its position aiding all through the stream (GNSS at
# 5-10 Hz: a fix at least every 0.4 s on average), not just at its start.
# (but the first 12 ticks of an episode, before the delayed horizon fills, and the lost ticks)
assert st["nav_predict"]["ticks"] >= 0.95 * j["ticks"], st["nav_predict"]["ticks"]
assert st[aiding]["ticks"] >= j["ticks"] / 40, st[aiding]["ticks"]
for phase in ("collecting", "offline_training_accumulate", "offline_training_solve", "online",
              "snapshot_missed_held"):
    assert j["phases"][phase]["ticks"] > 0, f"phase {phase} never ran in the stream"
assert worst <= period_max, f"worst period {worst:.0f} > {period_max:.0f}"
assert latency <= latency_max, f"worst command latency {latency:.0f} > {latency_max:.0f}"
PY
    ;;
  commands)
    image="$3"; shift 3
    out="$("$wcet" --target cortex-m7 --image "$image" "$@")"
    line="$(grep '^rotor commands equal to the host recording' <<<"$out")"
    echo "$line"
    python3 - "$line" <<'PY'
import re, sys
m = re.search(r': (\d+) of (\d+) ticks', sys.argv[1])
assert m, sys.argv[1]
equal, ticks = int(m.group(1)), int(m.group(2))
assert ticks >= 4500 and equal == ticks, f"{equal} of {ticks} rotor commands equal to the host's"
PY
    ;;
  *) echo "unknown mode $mode" >&2; exit 2 ;;
esac
