#!/usr/bin/env python3
"""The tables of docs/results.md, "A plant the firmware does not know exactly".

Runs windhover-campaign with the true plant's mass, inertia or thrust coefficient off the
firmware's belief (the paper's Table 1) and no payload, no wind, and prints Markdown:
  1. true mass +20 %: MSE_T of nominal, neuro (mean over the seeds; with the Z-integrator
     hand-over, the default, and with the paper's law as printed, --mass-handover off) and
     oracle, six trajectories;
  2. +-20 % on mass, inertia and thrust coefficient: the same, mean over the six trajectories.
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


def fly(flag=None, factor=None, handover="on"):
    # The neuro rows with the Z-integrator hand-over (--mass-handover on); "off" is the
    # paper's law, flown for the neuro column only (nominal and oracle never hand over).
    cmd = [args.campaign, "--payload", "none", "--seeds", str(args.seeds), "--mass-handover", handover,
           "--estimators", ",".join(ESTIMATORS), "--json"]
    if args.jobs:
        cmd += ["--jobs", str(args.jobs)]
    if handover == "off":
        cmd[cmd.index("--estimators") + 1] = "neuro"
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


heavy = fly("mass", 1.2)
paper_law = fly("mass", 1.2, handover="off")
print("True mass 1.2 × 0.52 kg = 0.624 kg, firmware believes 0.52 kg; no payload, no wind; MSE_T [m]"
      " (neuro: `--mass-handover on`, mean ± sd over seeds 1..%d; *paper's law*: neuro with"
      " `--mass-handover off`, the default)." % args.seeds)
print()
print("| trajectory | nominal | neuro | dob | rls | oracle | neuro < nominal | neuro, paper's law |")
print("|---|---:|---:|---:|---:|---:|---|---:|")
all_better = True
for traj, v in heavy.items():
    better = v["neuro"][0] < v["nominal"][0]
    all_better &= better
    print("| %s | %s | %s | %s | %s | %s | %s | %s |" % (
        traj, cell(v["nominal"]), cell(v["neuro"]), cell(v["dob"]), cell(v["rls"]), cell(v["oracle"]),
        "yes" if better else "**no**", cell(paper_law[traj]["neuro"])))
print()
print("Neuro beats nominal in every row: %s." % ("yes" if all_better else "NO"))
print()
print("MSE_T [m], mean over the six trajectories (neuro: `--mass-handover on`, each trajectory's mean over"
      " seeds 1..%d); no payload, no wind." % args.seeds)
print()
print("| true plant | nominal | neuro | dob | rls | oracle |")
print("|---|---:|---:|---:|---:|---:|")
cases = [(None, 1.0, "as believed (Table 1)")]
for flag, what in (("mass", "mass"), ("inertia", "inertia Ix, Iy, Iz"), ("thrust", "thrust coefficient b")):
    for f in (0.8, 1.2):
        cases.append((flag, f, "%s × %.1f" % (what, f)))
for flag, f, label in cases:
    t = heavy if (flag, f) == ("mass", 1.2) else fly(flag, f)
    means = [sum(v[e][0] for v in t.values()) / len(t) for e in ESTIMATORS]
    print("| %s | %.4f | %.4f | %.4f | %.4f | %.4f |" % ((label,) + tuple(means)))
sys.exit(0)
