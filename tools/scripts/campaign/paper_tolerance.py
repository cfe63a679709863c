#!/usr/bin/env python3
"""Counts the cells of the paper's tables that windhover reproduces within the paper's tolerance
(+-10 %, or +-0.002 absolute where the paper's value is below 0.02: the rule of
tools/lib/campaign/paper_tables.hpp), per experiment and estimator column, from
windhover-campaign --json (mean over the seeds).

  tools/scripts/campaign/paper_tolerance.py [--bin build/bin] [--seeds 3] [--jobs 2]
      [--experiments payload-step,wind-step] [--campaign-args "--bootstrap none"] [--save FILE] [--json]

Tables 3-4 are the payload step (MSE, MAX), Tables 5-6 the wind step; each has a PID (nominal)
and a Neuro column of 6 trajectories x 8 cells = 48 cells.
"""
import argparse
import json
import os
import shlex
import subprocess
import sys

CELLS = ["mse_x", "mse_y", "mse_z", "mse_t", "max_x", "max_y", "max_z", "max_t"]


def within(ours, paper):
    tol = 0.002 if paper < 0.02 else 0.10 * paper
    return paper - tol <= ours <= paper + tol


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(here, "..", "..", "..", "build", "bin"))
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--experiments", default="payload-step,wind-step")
    ap.add_argument("--campaign-args", default="",
                    help="more windhover-campaign flags, e.g. \"--bootstrap none --mass-handover off\" (the defaults "
                         "before issue 23)")
    ap.add_argument("--save", help="also write windhover-campaign's JSON (the means, per row) to this file")
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    a = ap.parse_args()
    out = subprocess.run([os.path.join(a.bin, "windhover-campaign"), "--experiments", a.experiments,
                          "--estimators", "nominal,neuro", "--seeds", str(a.seeds), "--jobs",
                          str(a.jobs), "--json"] + shlex.split(a.campaign_args), check=True, capture_output=True,
                         text=True)
    j = json.loads(out.stdout)
    if a.save:
        with open(a.save, "w") as f:
            f.write(out.stdout)
    result = {}
    for e in j["experiments"]:
        for row in e["rows"]:
            if not row.get("paper"):
                continue
            key = f'{e["name"]} {row["estimator"]}'
            r = result.setdefault(key, {"within": 0, "cells": 0, "outside": []})
            for c in CELLS:
                ours, paper = row["mean"][c], row["paper"][c]
                r["cells"] += 1
                if within(ours, paper):
                    r["within"] += 1
                else:
                    r["outside"].append(f'{row["trajectory"]} {c}: {ours:.4f} (paper {paper})')
    if a.json:
        print(json.dumps(result, indent=1))
        return 0
    flags = f" {a.campaign_args}" if a.campaign_args else ""
    print(f"seeds 1..{a.seeds}{flags}; cells within the paper's tolerance (mean over the seeds)")
    for key, r in result.items():
        print(f'{key}: {r["within"]} of {r["cells"]}')
        for o in r["outside"]:
            print(f"    outside: {o}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
