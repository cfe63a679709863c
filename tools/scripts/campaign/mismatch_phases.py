#!/usr/bin/env python3
"""Where the error of a mis-known plant is made: docs/results.md, "A plant the firmware does not
know exactly" (why neuro without a bootstrap loses to nominal on a vehicle stronger than believed).

Flies windhover-sim, no payload, no wind, seed 1, the six trajectories, with the true plant's mass
or thrust coefficient 20 % off (and as believed), for nominal, neuro without a bootstrap
(--bootstrap none: the nominal values until the networks are trained, about 2.8 s), neuro with
the default rls bootstrap, rls and oracle, and prints Markdown: the mean Euclidean tracking error
(24) [m] over the first 3 s (t_k <= 3 s) and over the rest of the flight, mean over the six
trajectories, and the whole flight's MSE_T.
Usage: tools/scripts/campaign/mismatch_phases.py [build/bin/windhover-sim] [--jobs N]
"""
import argparse
import collections
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("sim", nargs="?", default="build/bin/windhover-sim")
ap.add_argument("--jobs", type=int, default=2, help="flights in parallel (default 2)")
args = ap.parse_args()

PLANTS = (  # label, flags
    ("as believed", []),
    ("mass × 0.8", ["--plant-mass-scale", "0.8"]),
    ("mass × 1.2", ["--plant-mass-scale", "1.2"]),
    ("thrust coefficient b × 0.8", ["--plant-thrust-scale", "0.8"]),
    ("thrust coefficient b × 1.2", ["--plant-thrust-scale", "1.2"]),
)
ESTIMATORS = (
    ("nominal", ["--estimator", "nominal"]),
    ("neuro, `--bootstrap none`", ["--estimator", "neuro", "--bootstrap", "none"]),
    ("neuro (default: `--bootstrap rls`)", ["--estimator", "neuro"]),
    ("rls", ["--estimator", "rls"]),
    ("oracle", ["--estimator", "oracle"]),
)
TRAJECTORIES = ("linear", "circular", "helical", "cyclic-helical", "lemniscate", "helical-lemniscate")
SPLIT_S = 3.0


def fly(job):
    p, e, traj, tmp = job
    path = os.path.join(tmp, "%d-%d-%s.csv" % (p, e, traj))
    cmd = [args.sim, "--payload", "none", "--trajectory", traj, "--seed", "1", "--csv", path, "--json"]
    cmd += PLANTS[p][1] + ESTIMATORS[e][1]
    j = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    early, late = [], []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            err = math.sqrt(sum((float(r["ref_%s_m" % a]) - float(r["%s_m" % a])) ** 2 for a in "xyz"))
            (early if float(r["t_s"]) <= SPLIT_S + 1e-9 else late).append(err)
    os.remove(path)
    return job[:3], (sum(early) / len(early), sum(late) / len(late), j["mse_t"])


res = {}
with tempfile.TemporaryDirectory(prefix="phases-") as tmp:
    jobs = [(p, e, t, tmp) for p in range(len(PLANTS)) for e in range(len(ESTIMATORS)) for t in TRAJECTORIES]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for key, r in pool.map(fly, jobs):
            res[key] = r

print("No payload, no wind, seed 1; mean Euclidean error (24) [m] over t <= %g s and over t > %g s, and"
      " MSE_T of the whole flight, each the mean over the six trajectories." % (SPLIT_S, SPLIT_S))
print()
print("| true plant | estimator | error, t <= %g s | error, t > %g s | MSE_T |" % (SPLIT_S, SPLIT_S))
print("|---|---|---:|---:|---:|")
for p, (plabel, _) in enumerate(PLANTS):
    for e, (elabel, _) in enumerate(ESTIMATORS):
        rs = [res[(p, e, t)] for t in TRAJECTORIES]
        print("| %s | %s | %.4f | %.4f | %.4f |" % (
            plabel, elabel, sum(r[0] for r in rs) / 6, sum(r[1] for r in rs) / 6, sum(r[2] for r in rs) / 6))
sys.exit(0)
