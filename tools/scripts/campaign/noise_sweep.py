#!/usr/bin/env python3
"""White sensor noise through the scenario file's [sensors] keys against the noise-free flight
of the same seed: every estimator, the paper's payload-step and wind-step experiments
(tools/scenarios/paper/2-payload-step.toml, 4-wind-step.toml), the six trajectories, seeds 1..N.

  tools/scripts/campaign/noise_sweep.py [--bin build/bin] [--seeds 10] [--jobs 2]
      [--pos-sigma-m 0.03] [--att-sigma-deg 0.3] [--trajectories all|a,b] [--estimators ...]
      [--experiments payload-step,wind-step] [--bound 1.30] [--check] [--json]

Each case flies windhover-sim --scenario FILE --trajectory T --estimator E --seed S --json
twice: the paper's file as it is, and the same file with pos_sigma_m / att_sigma_rad in
[sensors] (one draw per axis per control period, seeded by the same seed). A flight is stable
when its failsafe never engaged, no network was reset and no non-finite output was replaced.
The table gives, per experiment and estimator, the noise-free and noisy MSE_T and MAX_T (mean
+- sample SD over trajectories x seeds), the worst noisy / noise-free ratio of each, and how
many flights stay within the bound. --check exits 1 unless every flight is stable and within.
"""
import argparse
import concurrent.futures
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

TRAJECTORIES = ["linear", "circular", "helical", "cyclic-helical", "lemniscate", "helical-lemniscate"]
ESTIMATORS = ["nominal", "neuro", "dob", "rls", "oracle"]
FILES = {"payload-step": "2-payload-step.toml", "wind-step": "4-wind-step.toml"}


def fly(sim, scenario, traj, est, seed):
    out = subprocess.run([sim, "--scenario", scenario, "--trajectory", traj, "--estimator", est,
                          "--seed", str(seed), "--json"], check=True, capture_output=True,
                         text=True, timeout=300)
    j = json.loads(out.stdout)
    fs = j["failsafe"]
    resets = 0
    for ch in ("mass", "dist_x", "dist_y"):
        c = j.get("estimators", {}).get(ch, {})
        resets += sum(c.get(k, 0) for k in ("resets_non_finite", "resets_divergence", "resets_mu_limit"))
    # A diverged flight's metrics are not finite; its JSON has null for them.
    mse_t = j["mse_t"] if isinstance(j["mse_t"], float) else math.inf
    max_t = j["max_t"] if isinstance(j["max_t"], float) else math.inf
    stable = (not fs["engaged"] and resets == 0
              and j["command_audit"]["non_finite_outputs"] == 0
              and math.isfinite(mse_t) and math.isfinite(max_t))
    return {"mse_t": mse_t, "max_t": max_t, "stable": stable,
            "failsafe": fs["level"] if fs["engaged"] else None, "resets": resets}


def mean_sd(xs):
    if not all(math.isfinite(x) for x in xs):
        return math.inf, math.inf
    return statistics.fmean(xs), (statistics.stdev(xs) if len(xs) > 1 else 0.0)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(root, "build", "bin"))
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--pos-sigma-m", type=float, default=0.03)
    ap.add_argument("--att-sigma-deg", type=float, default=0.3)
    ap.add_argument("--trajectories", default="all")
    ap.add_argument("--estimators", default=",".join(ESTIMATORS))
    ap.add_argument("--experiments", default="payload-step,wind-step")
    ap.add_argument("--bound", type=float, default=1.30, help="noisy / noise-free, MSE_T and MAX_T")
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    sim = os.path.join(a.bin, "windhover-sim")
    trajs = TRAJECTORIES if a.trajectories == "all" else a.trajectories.split(",")
    ests = a.estimators.split(",")
    exps = a.experiments.split(",")
    for e in exps:
        if e not in FILES:
            print(f"noise_sweep.py: unknown experiment {e!r} (payload-step, wind-step)", file=sys.stderr)
            return 2
    att_sigma_rad = math.radians(a.att_sigma_deg)
    with tempfile.TemporaryDirectory() as tmp:
        files = {}
        for e in exps:
            clean = os.path.join(root, "tools", "scenarios", "paper", FILES[e])
            text = open(clean).read()
            if "[sensors]" in text:
                print(f"noise_sweep.py: {clean} has a [sensors] table already", file=sys.stderr)
                return 2
            noisy = os.path.join(tmp, f"{e}-noisy.toml")
            with open(noisy, "w") as f:
                f.write(text + f"\n[sensors]\npos_sigma_m = {a.pos_sigma_m!r}\natt_sigma_rad = {att_sigma_rad!r}\n")
            files[e] = (clean, noisy)
        cases = [(e, est, t, s) for e in exps for est in ests for t in trajs for s in range(1, a.seeds + 1)]
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            clean_f = {c: pool.submit(fly, sim, files[c[0]][0], c[2], c[1], c[3]) for c in cases}
            noisy_f = {c: pool.submit(fly, sim, files[c[0]][1], c[2], c[1], c[3]) for c in cases}
            flights = {c: (clean_f[c].result(), noisy_f[c].result()) for c in cases}
    rows = []
    ok = True
    for e in exps:
        for est in ests:
            cs = [c for c in cases if c[0] == e and c[1] == est]
            clean = [flights[c][0] for c in cs]
            noisy = [flights[c][1] for c in cs]
            r_mse = [n["mse_t"] / c["mse_t"] for c, n in zip(clean, noisy)]
            r_max = [n["max_t"] / c["max_t"] for c, n in zip(clean, noisy)]
            within = sum(1 for x, y, n in zip(r_mse, r_max, noisy) if x <= a.bound and y <= a.bound and n["stable"])
            unstable = [f"{c[2]} seed {c[3]}: {flights[c][1]['failsafe'] or 'resets'}" for c in cs if not flights[c][1]["stable"]]
            worst = max(range(len(cs)), key=lambda i: max(r_mse[i], r_max[i]))
            row = {"experiment": e, "estimator": est, "flights": len(cs),
                   "clean_mse_t": mean_sd([c["mse_t"] for c in clean]),
                   "noisy_mse_t": mean_sd([n["mse_t"] for n in noisy]),
                   "clean_max_t": mean_sd([c["max_t"] for c in clean]),
                   "noisy_max_t": mean_sd([n["max_t"] for n in noisy]),
                   "worst_mse_ratio": max(r_mse), "worst_max_ratio": max(r_max),
                   "worst_case": f"{cs[worst][2]} seed {cs[worst][3]}",
                   "within": within, "unstable": unstable}
            ok = ok and within == len(cs)
            rows.append(row)
    if a.json:
        def finite_or_null(v):
            if isinstance(v, float):
                return v if math.isfinite(v) else None
            if isinstance(v, (list, tuple)):
                return [finite_or_null(x) for x in v]
            if isinstance(v, dict):
                return {k: finite_or_null(x) for k, x in v.items()}
            return v
        rows = finite_or_null(rows)
        print(json.dumps({"pos_sigma_m": a.pos_sigma_m, "att_sigma_deg": a.att_sigma_deg, "seeds": a.seeds,
                          "trajectories": trajs, "bound": a.bound, "rows": rows}, indent=1))
    else:
        print(f"White noise per sample: position {a.pos_sigma_m * 100:g} cm, attitude {a.att_sigma_deg:g}° "
              f"(1 sigma, each axis); {len(trajs)} trajectories x seeds 1..{a.seeds} per row; "
              f"ratio = noisy / noise-free flight of the same trajectory and seed.\n")
        print("| experiment | estimator | MSE_T noise-free | MSE_T noisy | MAX_T noise-free | MAX_T noisy "
              f"| worst MSE_T ratio | worst MAX_T ratio | stable and within {a.bound:g} × |")
        print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
        for r in rows:
            f2 = lambda ms: f"{ms[0]:.4f} ± {ms[1]:.4f}"
            print(f"| {r['experiment']} | {r['estimator']} | {f2(r['clean_mse_t'])} | {f2(r['noisy_mse_t'])} | "
                  f"{f2(r['clean_max_t'])} | {f2(r['noisy_max_t'])} | {r['worst_mse_ratio']:.3f} | "
                  f"{r['worst_max_ratio']:.3f} | {r['within']}/{r['flights']} |")
        for r in rows:
            for u in r["unstable"]:
                print(f"unstable: {r['experiment']} {r['estimator']} {u}")
    if a.check and not ok:
        print("noise_sweep.py: some flight is unstable or beyond the bound", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
