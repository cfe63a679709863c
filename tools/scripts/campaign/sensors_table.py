#!/usr/bin/env python3
"""The "Sensors" tables of docs/results.md: the paper's payload-step and wind-step experiments
flown on each sensor profile (ideal, mocap, gnss; docs/model.md "Sensors"), every estimator,
the six trajectories, seeds 1..N.

  tools/scripts/campaign/sensors_table.py [--bin build/bin] [--seeds 10] [--jobs 2]
      [--profiles ideal,mocap,gnss] [--estimators ...] [--experiments payload-step,wind-step]

Each case is `windhover-sim --scenario FILE --sensors P --trajectory T --estimator E --seed S
--json` (FILE: tools/scenarios/paper/2-payload-step.toml, 4-wind-step.toml). Per experiment,
profile and estimator the table gives MSE_T and MAX_T (mean +- sample SD over trajectories x
seeds), in how many flights the failsafe engaged, and the onboard EKF's position and attitude
RMS error against the plant's truth (mean and worst flight; ideal flies without the EKF).
A last line per experiment says whether neuro beat nominal in every trajectory row of every
profile (mean over the seeds).
"""
import argparse
import concurrent.futures
import json
import math
import os
import statistics
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from noise_sweep import ESTIMATORS, FILES, TRAJECTORIES, mean_sd  # noqa: E402  (the same grid and statistics)


def fly(sim, scenario, profile, traj, est, seed):
    out = subprocess.run([sim, "--scenario", scenario, "--sensors", profile, "--trajectory", traj,
                          "--estimator", est, "--seed", str(seed), "--json"],
                         check=True, capture_output=True, text=True, timeout=600)
    j = json.loads(out.stdout)
    nav = j.get("nav")
    num = lambda v: v if isinstance(v, (int, float)) else math.inf
    return {"mse_t": num(j["mse_t"]), "max_t": num(j["max_t"]), "failsafe": bool(j["failsafe"]["engaged"]),
            "pos_rms": num(nav["pos_rms_m"]) if nav else None, "att_rms": num(nav["att_rms_deg"]) if nav else None}


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(root, "build", "bin"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--profiles", default="ideal,mocap,gnss")
    ap.add_argument("--estimators", default=",".join(ESTIMATORS))
    ap.add_argument("--experiments", default="payload-step,wind-step")
    a = ap.parse_args()
    sim = os.path.join(a.bin, "windhover-sim")
    profiles, ests, exps = a.profiles.split(","), a.estimators.split(","), a.experiments.split(",")
    for e in exps:
        if e not in FILES:
            sys.exit(f"sensors_table.py: unknown experiment {e!r} (payload-step, wind-step)")
    cases = [(x, p, t, e, s) for x in exps for p in profiles for e in ests for t in TRAJECTORIES
             for s in range(1, a.seeds + 1)]
    scen = {x: os.path.join(root, "tools", "scenarios", "paper", FILES[x]) for x in exps}
    with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
        res = dict(zip(cases, pool.map(lambda c: fly(sim, scen[c[0]], c[1], c[2], c[3], c[4]), cases)))

    fmt = lambda m, sd: "∞" if not math.isfinite(m) else f"{m:.4f} ± {sd:.4f}"
    for x in exps:
        print(f"\n{x}, 15 s; {len(TRAJECTORIES)} trajectories × seeds 1..{a.seeds} per row (mean ± SD); "
              "failsafe: flights in which it engaged; EKF: position [m] and attitude [°] RMS error against "
              "the truth, mean (worst flight).\n")
        print("| sensors | estimator | MSE_T | MAX_T | failsafe | EKF position RMS | EKF attitude RMS |")
        print("|---|---|---:|---:|---:|---:|---:|")
        for p in profiles:
            for e in ests:
                rs = [res[(x, p, t, e, s)] for t in TRAJECTORIES for s in range(1, a.seeds + 1)]
                fs = sum(r["failsafe"] for r in rs)
                if rs[0]["pos_rms"] is None:
                    pos = att = "—"
                else:
                    pr = [r["pos_rms"] for r in rs]
                    ar = [r["att_rms"] for r in rs]
                    pos = f"{statistics.fmean(pr):.4f} ({max(pr):.4f})"
                    att = f"{statistics.fmean(ar):.3f} ({max(ar):.3f})"
                print(f"| {p} | {e} | {fmt(*mean_sd([r['mse_t'] for r in rs]))} | "
                      f"{fmt(*mean_sd([r['max_t'] for r in rs]))} | {fs} of {len(rs)} | {pos} | {att} |")
        if "neuro" in ests and "nominal" in ests:
            rows = []
            for p in profiles:
                for t in TRAJECTORIES:
                    n = statistics.fmean(res[(x, p, t, "neuro", s)]["mse_t"] for s in range(1, a.seeds + 1))
                    m = statistics.fmean(res[(x, p, t, "nominal", s)]["mse_t"] for s in range(1, a.seeds + 1))
                    rows.append((p, t, n < m))
            lost = [f"{p} {t}" for p, t, w in rows if not w]
            print(f"\nNeuro below nominal in MSE_T (mean over the seeds) in {sum(w for _, _, w in rows)} of "
                  f"{len(rows)} profile × trajectory rows" + (f"; not in: {', '.join(lost)}." if lost else "."))


if __name__ == "__main__":
    main()
