#!/usr/bin/env python3
"""The onboard EKF's consistency on the plant's own sensors (docs/estimator.md, "On the plant's
sensors"): seeds 1..N of one flight (default: the paper's payload step, helical lemniscate,
neuro, --sensors gnss), each flown by windhover-navlog, which holds the flying EKF against the
plant's truth every tick and runs shadow EKFs on the same sensor frames.

  tools/scripts/campaign/nav_consistency.py [--bin build/bin] [--seeds 20] [--jobs 2]
      [--sensors gnss] [--estimator neuro] [--experiment payload-step] [--check]

Printed: NEES of position, velocity and attitude on the EKF's horizon against the 95 % chi-square
bounds (how often each seed's value is inside chi2(3)'s, how often the seeds' mean is inside
chi2(3 N) / N's, the time-average); the att30 shadow's convergence from a 30 deg initial attitude
error; the gyro and accelerometer bias estimates against the plant's IMU biases at the end;
the outage shadow's horizontal drift over a 5 s GNSS outage; the nodelay shadow's position RMS
against the delay-compensated one on the same frames. --check exits 1 if a bound stated in
BOUNDS below is not met (the CTest nav_consistency runs it).
"""
import argparse
import concurrent.futures
import json
import math
import os
import statistics
import subprocess
import sys

FILES = {"payload-step": "2-payload-step.toml", "wind-step": "4-wind-step.toml"}

# The bounds --check asserts (docs/estimator.md gives the measured values beside them).
BOUNDS = {
    # The time-average NEES of each block (3 if consistent). Position is over-confident: the
    # receiver's Gauss-Markov bias is not a state and the inflated fix sigma covers it only in
    # part (docs/estimator.md "GNSS bias"); the bound holds the inflation's gain (with the
    # white-noise sigma of 0.3 / 0.5 m it was above 120).
    "nees_avg_max": {"pos": 100.0, "vel": 4.5, "att": 4.5},
    # Share of single (seed, tick) values inside chi2(3)'s 95 % band, velocity and attitude.
    "nees_single_inside_min": {"vel": 0.80, "att": 0.75},
    "att30_final_max_deg": 5.0,        # every seed's attitude error at the end of the flight
    "gyro_bias_err_sigma_max": 3.5,    # |estimate - plant's| / the filter's sigma, worst axis and seed
    "accel_bias_err_sigma_max": 3.5,
    "outage_drift_max_m": 2.0,         # horizontal drift over the 5 s outage, worst seed
    "nodelay_ratio_min": 1.20,         # velocity RMS without / with delay compensation, mean over seeds
}


def gammainc_lower(a, x):
    """Regularized lower incomplete gamma P(a, x) (series; continued fraction above a + 1)."""
    if x <= 0:
        return 0.0
    if x < a + 1:
        term = s = 1.0 / a
        n = a
        while abs(term) > 1e-15 * abs(s):
            n += 1
            term *= x / n
            s += term
        return s * math.exp(-x + a * math.log(x) - math.lgamma(a))
    # Lentz's continued fraction for Q(a, x).
    b = x + 1 - a
    c = 1e300
    d = 1 / b
    h = d
    i = 1
    while True:
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = 1e-300 if abs(d) < 1e-300 else d
        c = b + an / c
        c = 1e-300 if abs(c) < 1e-300 else c
        d = 1 / d
        delta = d * c
        h *= delta
        if abs(delta - 1) < 1e-15:
            break
        i += 1
    return 1.0 - math.exp(-x + a * math.log(x) - math.lgamma(a)) * h


def chi2_quantile(k, p):
    """x with P(chi2(k) <= x) = p, by bisection."""
    lo, hi = 0.0, max(10.0, 10.0 * k)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if gammainc_lower(0.5 * k, 0.5 * mid) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def fly(navlog, scenario, sensors, est, traj, seed):
    out = subprocess.run([navlog, "--scenario", scenario, "--sensors", sensors, "--estimator", est,
                          "--trajectory", traj, "--seed", str(seed), "--json"],
                         check=True, capture_output=True, text=True, timeout=900)
    return json.loads(out.stdout)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", "..", ".."))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bin", default=os.path.join(root, "build", "bin"))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--sensors", default="gnss")
    ap.add_argument("--estimator", default="neuro")
    ap.add_argument("--trajectory", default="helical-lemniscate")
    ap.add_argument("--experiment", default="payload-step", choices=sorted(FILES))
    ap.add_argument("--check", action="store_true", help="exit 1 when a bound of BOUNDS is not met")
    ap.add_argument("--cache", help="reuse (or write) the flights' JSON in this file (analysis only)")
    a = ap.parse_args()
    if a.seeds < 2:
        sys.exit("nav_consistency.py: --seeds must be at least 2")
    navlog = os.path.join(a.bin, "windhover-navlog")
    scenario = os.path.join(root, "tools", "scenarios", "paper", FILES[a.experiment])
    seeds = list(range(1, a.seeds + 1))
    if a.cache and os.path.exists(a.cache):
        with open(a.cache) as f:
            runs = json.load(f)
    else:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            runs = list(pool.map(lambda s: fly(navlog, scenario, a.sensors, a.estimator, a.trajectory, s), seeds))
        if a.cache:
            with open(a.cache, "w") as f:
                json.dump(runs, f)

    n = len(runs)
    lo1, hi1 = chi2_quantile(3, 0.025), chi2_quantile(3, 0.975)
    lon, hin = chi2_quantile(3 * n, 0.025) / n, chi2_quantile(3 * n, 0.975) / n
    failed = []

    def check(name, ok, what):
        if not ok:
            failed.append(f"{name}: {what}")

    print(f"EKF consistency on the plant's sensors: {a.experiment}, {a.trajectory}, {a.estimator}, "
          f"--sensors {a.sensors}, seeds 1..{n} (windhover-navlog; NEES on the horizon from "
          f"{runs[0]['nees']['from_s']:.1f} s)\n")
    failsafes = sum(1 for r in runs if r["run"]["failsafe"]["engaged"])
    print(f"failsafe engaged in {failsafes} of {n} flights; EKF position RMS (output, from 1 s) "
          f"mean {statistics.mean(r['pos_rms_from_1s_m'] for r in runs):.3f} m, "
          f"worst {max(r['pos_rms_from_1s_m'] for r in runs):.3f} m\n")
    print(f"| NEES (3 dof) | time-average of the seeds' mean | seeds' mean inside [{lon:.2f}, {hin:.2f}] "
          f"(below, above) | single values inside [{lo1:.3f}, {hi1:.2f}] |")
    print("|---|---:|---:|---:|")
    for block in ("pos", "vel", "att"):
        series = [r["nees"][block] for r in runs]
        ticks = min(len(s) for s in series)
        mean_t = [sum(s[k] for s in series) / n for k in range(ticks)]
        inside = sum(1 for m in mean_t if lon <= m <= hin) / ticks
        below = sum(1 for m in mean_t if m < lon) / ticks
        above = sum(1 for m in mean_t if m > hin) / ticks
        single = sum(1 for s in series for v in s[:ticks] if lo1 <= v <= hi1) / (ticks * n)
        avg = statistics.mean(mean_t)
        print(f"| {block} | {avg:.2f} | {100 * inside:.1f} % ({100 * below:.1f} %, {100 * above:.1f} %) | {100 * single:.1f} % |")
        check(f"NEES {block} average", avg <= BOUNDS["nees_avg_max"][block], f"{avg:.2f} > {BOUNDS['nees_avg_max'][block]}")
        if block in BOUNDS["nees_single_inside_min"]:
            check(f"NEES {block} inside", single >= BOUNDS["nees_single_inside_min"][block],
                  f"single values inside chi2(3)'s band {100 * single:.1f} % < {100 * BOUNDS['nees_single_inside_min'][block]:.0f} %")
    print()

    att = [r["shadows"]["att30"] for r in runs]
    conv = [x["below_2deg_from_s"] for x in att]
    worst_conv = math.inf if any(c is None for c in conv) else max(conv)
    print(f"30 deg initial attitude error (att30 shadow, told 30 deg): initial error "
          f"{min(x['initial_error_deg'] for x in att):.1f}..{max(x['initial_error_deg'] for x in att):.1f} deg; "
          f"below 2 deg for good after {worst_conv:.2f} s at worst (median {statistics.median(c if c is not None else math.inf for c in conv):.2f} s); "
          f"largest error after 5 s {max(x['max_error_after_5s_deg'] for x in att):.2f} deg, "
          f"at the end {max(x['final_error_deg'] for x in att):.2f} deg")
    never = sum(1 for c in conv if c is None)
    print(f"  ({never} of {n} seeds not below 2 deg for good within the flight)")
    worst_final = max(x['final_error_deg'] for x in att)
    check("att30", worst_final <= BOUNDS["att30_final_max_deg"], f"{worst_final:.2f} deg at the end")

    def bias_line(kind, unit, scale):
        errs, sig, rel = [], [], []
        for r in runs:
            b = r["bias"]
            est, true, sd = b[f"{kind}_est_{unit}"], b[f"{kind}_true_{unit}"], b[f"{kind}_sigma_{unit}"]
            e = [est[i] - true[i] for i in range(3)]
            errs.append(math.sqrt(sum(x * x for x in e)) * scale)
            sig.append(max(abs(e[i]) / sd[i] for i in range(3)))
            rel.append(math.sqrt(sum(x * x for x in e)) / math.sqrt(sum(x * x for x in true)))
        return errs, sig, rel

    ge, gs, gr = bias_line("gyro", "radps", 180 / math.pi)
    ae, as_, ar = bias_line("accel", "mps2", 1.0)
    true_g = statistics.mean(math.sqrt(sum(x * x for x in r["bias"]["gyro_true_radps"])) for r in runs) * 180 / math.pi
    true_a = statistics.mean(math.sqrt(sum(x * x for x in r["bias"]["accel_true_mps2"])) for r in runs)
    print(f"bias estimates at the end against the plant's IMU biases (|b| mean: gyro {true_g:.3f} deg/s, "
          f"accel {true_a:.3f} m/s^2): gyro error {statistics.mean(ge):.4f} deg/s mean, {max(ge):.4f} worst "
          f"({100 * statistics.median(gr):.1f} % of |b_g| median), <= {max(gs):.2f} sigma per axis; "
          f"accel error {statistics.mean(ae):.4f} m/s^2 mean, {max(ae):.4f} worst "
          f"({100 * statistics.median(ar):.1f} % of |b_a| median), <= {max(as_):.2f} sigma per axis")
    check("gyro bias", max(gs) <= BOUNDS["gyro_bias_err_sigma_max"], f"{max(gs):.2f} sigma")
    check("accel bias", max(as_) <= BOUNDS["accel_bias_err_sigma_max"], f"{max(as_):.2f} sigma")

    if "outage" in runs[0]["shadows"]:
        o = [r["shadows"]["outage"] for r in runs]
        drift = [x["drift_m"] for x in o]
        print(f"GNSS outage {o[0]['from_s']:.0f}-{o[0]['to_s']:.0f} s (outage shadow): horizontal error grows by "
              f"{statistics.mean(drift):.3f} m mean, {max(drift):.3f} m worst; the filter's horizontal sigma at "
              f"the end {statistics.mean(x['sigma_h_at_end_m'] for x in o):.3f} m mean; "
              f"error 1 s after {max(x['error_1s_after_m'] for x in o):.3f} m worst")
        check("outage", max(drift) <= BOUNDS["outage_drift_max_m"], f"{max(drift):.3f} m")
        sh = lambda name, key: [r["shadows"][name][key] for r in runs]
        nd, dl = sh("nodelay", "vel_rms_from_1s_mps"), sh("delayed", "vel_rms_from_1s_mps")
        ratio = statistics.mean(nd) / statistics.mean(dl)
        worse = sum(1 for x, y in zip(nd, dl) if x > y)
        ndp, dlp = sh("nodelay", "pos_rms_from_1s_m"), sh("delayed", "pos_rms_from_1s_m")
        ndb, dlb = sh("nodelay", "pos_less_gnss_bias_rms_from_1s_m"), sh("delayed", "pos_less_gnss_bias_rms_from_1s_m")
        print(f"without delay compensation (nodelay shadow, same frames, from 1 s): velocity RMS {statistics.mean(nd):.3f} m/s "
              f"against {statistics.mean(dl):.3f} m/s delay-compensated (ratio {ratio:.2f}; worse in {worse} of {n} seeds); "
              f"position RMS {statistics.mean(ndp):.3f} against {statistics.mean(dlp):.3f} m, "
              f"{statistics.mean(ndb):.3f} against {statistics.mean(dlb):.3f} m less the receiver's bias; GNSS gated "
              f"{sum(sh('nodelay', 'gnss_rejected_gate'))} against {sum(sh('delayed', 'gnss_rejected_gate'))}")
        check("nodelay", ratio >= BOUNDS["nodelay_ratio_min"], f"ratio {ratio:.2f}")
    if a.check:
        for f in failed:
            print(f"nav_consistency.py: bound not met: {f}", file=sys.stderr)
        return 1 if failed else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
