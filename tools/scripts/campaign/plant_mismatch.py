#!/usr/bin/env python3
"""The tables of docs/results.md, "A plant the firmware does not know exactly".

Runs windhover-campaign with the true plant's mass, inertia or thrust coefficient off the
firmware's belief (the paper's Table 1) and no payload, no wind, and prints Markdown:
  1. true mass +20 %: MSE_T of nominal, neuro (mean over the seeds) with the default flags
     (the rls bootstrap, the Z-integrator hand-over), dob, rls, oracle, and neuro without a
     bootstrap (--bootstrap none) and with the paper's law as printed (--bootstrap none
     --mass-handover off), six trajectories;
  2. +-20 % on mass and thrust coefficient, every trajectory (24 rows): nominal against neuro
     with the default flags and with --bootstrap none;
  3. +-20 % on mass, inertia and thrust coefficient: the five estimators with the default
     flags, mean over the six trajectories.
Usage: tools/scripts/campaign/plant_mismatch.py [build/bin/windhover-campaign] [--seeds N] [--jobs N]
"""
import argparse
import json
import subprocess
import sys

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("campaign", nargs="?", default="build/bin/windhover-campaign")
ap.add_argument("--seeds", type=int, default=10, help="seeds of the neuro rows (default 10)")
ap.add_argument("--jobs", type=int, default=None, help="flights in parallel (default: the campaign's)")
args = ap.parse_args()

ESTIMATORS = ("nominal", "neuro", "dob", "rls", "oracle")
NO_BOOTSTRAP = ["--bootstrap", "none"]
PAPERS_LAW = ["--bootstrap", "none", "--mass-handover", "off"]


def fly(flag=None, factor=None, extra=(), estimators=ESTIMATORS):
    # The default flags unless extra says otherwise (nominal, dob, rls and oracle never hand
    # over and have no bootstrap, so the variants fly the neuro column only).
    cmd = [args.campaign, "--payload", "none", "--seeds", str(args.seeds),
           "--estimators", ",".join(estimators), "--json"] + list(extra)
    if args.jobs:
        cmd += ["--jobs", str(args.jobs)]
    if flag:
        cmd += ["--plant-%s-scale" % flag, str(factor)]
    out = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    rows = out["experiments"][0]["rows"]
    table = {}
    for r in rows:
        table.setdefault(r["trajectory"], {})[r["estimator"]] = (r["mean"]["mse_t"], r["sd"]["mse_t"], r["runs"])
    return table


def cell(v):
    mean, sd, runs = v
    return "%.4f ± %.4f" % (mean, sd) if runs > 1 else "%.4f" % mean


cases = [(None, 1.0, "as believed (Table 1)")]
for flag, what in (("mass", "mass"), ("inertia", "inertia Ix, Iy, Iz"), ("thrust", "thrust coefficient b")):
    for f in (0.8, 1.2):
        cases.append((flag, f, "%s × %.1f" % (what, f)))
flown = {(flag, f): fly(flag, f) for flag, f, _ in cases}
# Neuro without a bootstrap where the vehicle's response to thrust is off (mass, b): the same
# networks flying the nominal values for their collection.
unbooted = {(flag, f): fly(flag, f, NO_BOOTSTRAP, ("neuro",)) for flag in ("mass", "thrust") for f in (0.8, 1.2)}
paper_law = fly("mass", 1.2, PAPERS_LAW, ("neuro",))

heavy = flown[("mass", 1.2)]
print("True mass 1.2 × 0.52 kg = 0.624 kg, firmware believes 0.52 kg; no payload, no wind; MSE_T [m]"
      " (neuro: mean ± sd over seeds 1..%d; *neuro*: the default flags, `--bootstrap rls` and the Z"
      " hand-over; *no bootstrap*: `--bootstrap none`; *paper's law*: `--bootstrap none --mass-handover off`)."
      % args.seeds)
print()
print("| trajectory | nominal | neuro | dob | rls | oracle | neuro < nominal | neuro, no bootstrap | neuro, paper's law |")
print("|---|---:|---:|---:|---:|---:|---|---:|---:|")
for traj, v in heavy.items():
    better = v["neuro"][0] < v["nominal"][0]
    print("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
        traj, cell(v["nominal"]), cell(v["neuro"]), cell(v["dob"]), cell(v["rls"]), cell(v["oracle"]),
        "yes" if better else "**no**", cell(unbooted[("mass", 1.2)][traj]["neuro"]),
        cell(paper_law[traj]["neuro"])))
print()
print("The true mass and thrust coefficient 20 %% off, every trajectory: MSE_T [m] of nominal and of neuro"
      " (mean over seeds 1..%d) with the default flags and with `--bootstrap none`." % args.seeds)
print()
print("| true plant | trajectory | nominal | neuro | neuro < nominal | neuro, no bootstrap | no bootstrap < nominal |")
print("|---|---|---:|---:|---|---:|---|")
wins = {"default": 0, "none": 0}
rows = 0
for flag, what in (("mass", "mass"), ("thrust", "thrust coefficient b")):
    for f in (0.8, 1.2):
        t = flown[(flag, f)]
        u = unbooted[(flag, f)]
        for traj, v in t.items():
            nom = v["nominal"][0]
            d, n = v["neuro"][0], u[traj]["neuro"][0]
            wins["default"] += d < nom
            wins["none"] += n < nom
            rows += 1
            print("| %s × %.1f | %s | %.4f | %.4f | %s | %.4f | %s |" % (
                what, f, traj, nom, d, "yes" if d < nom else "**no**", n, "yes" if n < nom else "**no**"))
print()
print("Neuro beats nominal in %d of %d rows with the default flags, in %d of %d with `--bootstrap none`."
      % (wins["default"], rows, wins["none"], rows))
print()
print("MSE_T [m], mean over the six trajectories (default flags; neuro: each trajectory's mean over"
      " seeds 1..%d); no payload, no wind." % args.seeds)
print()
print("| true plant | nominal | neuro | dob | rls | oracle |")
print("|---|---:|---:|---:|---:|---:|")
for flag, f, label in cases:
    t = flown[(flag, f)]
    means = [sum(v[e][0] for v in t.values()) / len(t) for e in ESTIMATORS]
    print("| %s | %.4f | %.4f | %.4f | %.4f | %.4f |" % ((label,) + tuple(means)))
sys.exit(0)
