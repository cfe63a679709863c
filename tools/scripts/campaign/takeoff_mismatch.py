#!/usr/bin/env python3
"""The take-off mismatch table of docs/results.md, "A start that is wrong from take-off".

Flies windhover-sim with a vehicle heavier than the firmware believes from t = 0: the true mass
1.5, 2 and 3 times the believed 0.52 kg (--payload none --plant-mass-scale F), and a payload of
twice the vehicle's mass carried from t = 0 and released at t = 7 s
(tools/scenarios/takeoff/payload-release.toml), over the six trajectories, for nominal, neuro
with each bootstrap (--bootstrap none: the nominal values cover the networks' collection;
rls, the default; dob), rls and oracle; neuro over seeds 1..N (the networks' initial weights),
the others once (nothing else in these flights is random). Prints Markdown: per case and
estimator, MSE_T and MAX_T [m] (mean over the flights), and the sink: the deepest the vehicle
falls below its reference in the first 3 s beyond the vertical error it started with,
max over t <= 3 s of (z_ref - z) - max(0, z_ref(0) - z(0)) (linear and circular start 5 m below
their reference), mean and worst flight; then the 3x-mass check of issue 23 per trajectory.
Usage: tools/scripts/campaign/takeoff_mismatch.py [build/bin/windhover-sim] [--seeds N] [--jobs N]
"""
import argparse
import collections
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("sim", nargs="?", default="build/bin/windhover-sim")
ap.add_argument("--seeds", type=int, default=10, help="seeds of the neuro rows (default 10)")
ap.add_argument("--jobs", type=int, default=2, help="flights in parallel (default 2)")
args = ap.parse_args()

RELEASE = os.path.normpath(os.path.join(here, "..", "..", "scenarios", "takeoff", "payload-release.toml"))
CASES = (  # label, flags
    ("true mass × 1.5 from t = 0", ["--payload", "none", "--plant-mass-scale", "1.5"]),
    ("true mass × 2 from t = 0", ["--payload", "none", "--plant-mass-scale", "2"]),
    ("true mass × 3 from t = 0", ["--payload", "none", "--plant-mass-scale", "3"]),
    ("payload 2 m from t = 0, released at 7 s", ["--scenario", RELEASE]),
)
ESTIMATORS = (  # label, flags, seeded
    ("nominal", ["--estimator", "nominal"], False),
    ("neuro, `--bootstrap none`", ["--estimator", "neuro", "--bootstrap", "none"], True),
    ("neuro, `--bootstrap rls` (default)", ["--estimator", "neuro", "--bootstrap", "rls"], True),
    ("neuro, `--bootstrap dob`", ["--estimator", "neuro", "--bootstrap", "dob"], True),
    ("rls", ["--estimator", "rls"], False),
    ("oracle", ["--estimator", "oracle"], False),
)
TRAJECTORIES = ("linear", "circular", "helical", "cyclic-helical", "lemniscate", "helical-lemniscate")
SINK_WINDOW_S = 3.0


def sink_m(path):
    """max over t <= 3 s of (z_ref - z) minus the start's own vertical error (at least 0)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    start = max(0.0, float(rows[0]["ref_z_m"]) - float(rows[0]["z_m"]))
    worst = 0.0
    for r in rows:
        if float(r["t_s"]) > SINK_WINDOW_S + 1e-9:
            break
        worst = max(worst, float(r["ref_z_m"]) - float(r["z_m"]) - start)
    return worst


def fly(job):
    case, est, traj, seed, tmp = job
    path = os.path.join(tmp, "%d-%d-%s-%d.csv" % (case, est, traj, seed))
    cmd = [args.sim] + CASES[case][1] + ESTIMATORS[est][1] + [
        "--trajectory", traj, "--seed", str(seed), "--csv", path, "--json"]
    j = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    s = sink_m(path)
    os.remove(path)
    return job[:4], {"mse_t": j["mse_t"], "max_t": j["max_t"], "sink": s,
                     "failsafe": j["failsafe"]["engaged"]}


runs = collections.defaultdict(list)
with tempfile.TemporaryDirectory(prefix="takeoff-") as tmp:
    jobs = [(c, e, t, s, tmp) for c in range(len(CASES)) for e in range(len(ESTIMATORS)) for t in TRAJECTORIES
            for s in (range(1, args.seeds + 1) if ESTIMATORS[e][2] else (1,))]
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for (case, est, traj, seed), r in pool.map(fly, jobs):
            runs[(case, est, traj)].append(r)


def mean(xs):
    return sum(xs) / len(xs)


print("No wind; the firmware believes the paper's 0.52 kg throughout; six trajectories, neuro over seeds 1..%d"
      " (the others are deterministic: one flight each). MSE_T, MAX_T [m]: mean over the flights; sink [m]: the"
      " deepest fall below the reference in the first %g s beyond the start's own vertical error, mean and worst"
      " flight; failsafe: flights in which it engaged." % (args.seeds, SINK_WINDOW_S))
for c, (label, _) in enumerate(CASES):
    print()
    print("**%s**" % label)
    print()
    print("| estimator | MSE_T | MAX_T | sink mean | sink worst | failsafe engaged |")
    print("|---|---:|---:|---:|---:|---:|")
    for e, (elabel, _, _) in enumerate(ESTIMATORS):
        rs = [r for t in TRAJECTORIES for r in runs[(c, e, t)]]
        print("| %s | %.4f | %.4f | %.3f | %.3f | %d of %d |" % (
            elabel, mean([r["mse_t"] for r in rs]), mean([r["max_t"] for r in rs]), mean([r["sink"] for r in rs]),
            max(r["sink"] for r in rs), sum(1 for r in rs if r["failsafe"]), len(rs)))

# Issue 23's bound: three times the mass, neuro with --bootstrap rls sinks less than 1.5 m and
# its MSE_T is within 20 % of rls alone, per trajectory (neuro: worst seed).
c3 = 2
boot = 2
rls = 4
print()
print("Three times the mass, per trajectory: neuro `--bootstrap rls` (worst of its seeds) against rls alone.")
print()
print("| trajectory | sink [m] | sink < 1.5 m | MSE_T | rls MSE_T | ratio | within 20 % |")
print("|---|---:|---|---:|---:|---:|---|")
all_ok = True
for t in TRAJECTORIES:
    b = runs[(c3, boot, t)]
    r = runs[(c3, rls, t)][0]
    sink = max(x["sink"] for x in b)
    mse = max(x["mse_t"] for x in b)
    ratio = mse / r["mse_t"]
    ok1, ok2 = sink < 1.5, ratio <= 1.2
    all_ok &= ok1 and ok2
    print("| %s | %.3f | %s | %.4f | %.4f | %.3f | %s |" % (
        t, sink, "yes" if ok1 else "**no**", mse, r["mse_t"], ratio, "yes" if ok2 else "**no**"))
print()
print("Both bounds hold on every trajectory: %s." % ("yes" if all_ok else "NO"))
sys.exit(0)
