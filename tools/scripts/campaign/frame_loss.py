#!/usr/bin/env python3
"""The frame-loss table of docs/results.md, "Learning under frame loss".

Flies windhover-sim, payload step, no wind, with each sensor frame dropped with probability
0, 1, 5, 10 and 20 % over the whole flight (--fault drop:P@0-15; the drops are seeded by
--seed), for the five estimators, the six trajectories and seeds 1..N, and prints Markdown:
per drop rate and estimator, MSE_T [m] (mean over trajectories and seeds, and the worst
flight), the fresh snapshots the flight task used, the learning samples (neuro: the mass
network's; dob, rls: the mass channel's) and, for neuro, how many of its networks finished an
offline training and, if some did not, the reasons the flights' JSON gives.
Usage: tools/scripts/campaign/frame_loss.py [build/bin/windhover-sim] [--seeds N] [--jobs N]
"""
import argparse
import collections
import concurrent.futures
import json
import subprocess
import sys

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("sim", nargs="?", default="build/bin/windhover-sim")
ap.add_argument("--seeds", type=int, default=10, help="seeds per flight (default 10)")
ap.add_argument("--jobs", type=int, default=2, help="flights in parallel (default 2)")
args = ap.parse_args()

DROPS = (0.0, 0.01, 0.05, 0.1, 0.2)
ESTIMATORS = ("nominal", "neuro", "dob", "rls", "oracle")
TRAJECTORIES = ("linear", "circular", "helical", "cyclic-helical", "lemniscate", "helical-lemniscate")
NETS = ("mass", "dist_x", "dist_y")


def fly(case):
    drop, est, traj, seed = case
    cmd = [args.sim, "--trajectory", traj, "--payload", "step", "--estimator", est, "--seed", str(seed), "--json"]
    if drop > 0:
        cmd += ["--fault", "drop:%g@0-15" % drop]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return case, json.loads(out)


cases = [(d, e, t, s) for d in DROPS for e in ESTIMATORS for t in TRAJECTORIES for s in range(1, args.seeds + 1)]
runs = collections.defaultdict(list)
with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
    for (drop, est, traj, seed), j in pool.map(fly, cases):
        runs[(drop, est)].append(j)

print("Payload step, no wind, 15 s; every sensor frame dropped with probability P over the whole flight"
      " (`--fault drop:P@0-15`); %d flights per row (six trajectories × seeds 1..%d). MSE_T [m]: mean and"
      " worst flight; snapshots: fresh ticks of 1500 the task controlled from (mean); samples: learning"
      " samples of the mass estimator (mean); trained: neural networks that finished their offline"
      " training, of three per flight." % (len(TRAJECTORIES) * args.seeds, args.seeds))
print()
print("| drop | estimator | MSE_T mean | MSE_T worst | snapshots | samples | trained | failsafe engaged |")
print("|---:|---|---:|---:|---:|---:|---:|---:|")
reasons = collections.Counter()
for drop in DROPS:
    for est in ESTIMATORS:
        js = runs[(drop, est)]
        mse = [j["mse_t"] for j in js]
        fresh = sum(j["failsafe"]["ticks"]["fresh"] for j in js) / len(js)
        engaged = sum(1 for j in js if j["failsafe"]["engaged"])
        samples = "—"
        trained = "—"
        if "estimators" in js[0]:
            samples = "%.0f" % (sum(j["estimators"]["mass"]["samples"] for j in js) / len(js))
        if est == "neuro":
            n = sum(1 for j in js for net in NETS if j["estimators"][net]["trained"])
            trained = "%d of %d" % (n, 3 * len(js))
            for j in js:
                for net in NETS:
                    if not j["estimators"][net]["trained"]:
                        reasons["%s: %s" % (net, j["estimators"][net]["reason"])] += 1
        print("| %g %% | %s | %.4f | %.4f | %.0f | %s | %s | %d |" % (
            100 * drop, est, sum(mse) / len(mse), max(mse), fresh, samples, trained, engaged))
print()
if reasons:
    print("Networks that never trained, by the reason the JSON gives: " +
          "; ".join("%s (%d)" % (r, n) for r, n in sorted(reasons.items())) + ".")
else:
    print("Every network of every neuro flight finished its offline training.")
sys.exit(0)
