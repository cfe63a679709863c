#!/usr/bin/python3
"""Plot the neural estimators' estimates against the true values from a windhover-sim CSV.

  plot_estimates.py mass FLIGHT.csv OUT.png [--title T]   estimated vs true mass (Figs. 14, 16)
  plot_estimates.py wind FLIGHT.csv OUT.png [--title T]   wind disturbance X and Y, and the mass
                                                          estimate, under wind (Fig. 19)
  plot_estimates.py stats FLIGHT.csv [--from S] [--to S]  the means docs/figures.md quotes (JSON)

FLIGHT.csv is the per-tick log of `windhover-sim --csv` (tools/lib/io/csv_log.cpp). A missing
or malformed file is refused with one line naming the file, line and cause, and exit code 2.
Run with Debian's /usr/bin/python3 and python3-matplotlib (tools/setup-deps.sh installs it).
"""

import argparse
import json
import math
import sys

from flight_csv import CsvError, read_flight

G_MPS2 = 9.81  # firmware/control/vehicle.hpp kGravity_mps2
TS_S = 0.01    # control period (paper, section 4)

MASS_COLUMNS = ["t_s", "mass_true_kg", "mass_est_kg"]
WIND_COLUMNS = MASS_COLUMNS + ["vz_mps", "dist_x_true_mps2", "dist_x_est_mps2",
                               "dist_y_true_mps2", "dist_y_est_mps2", "dist_z_true_mps2"]

TRUE_STYLE = {"color": "tab:blue", "linewidth": 1.6}
EST_STYLE = {"color": "tab:red", "linewidth": 1.0}


def onset_line(ax, label):
    # Both disturbances of the paper start at t = 4 s, (34), (35) and section 4.3.1.
    ax.axvline(4.0, color="0.5", linestyle=":", linewidth=1.0, label=label)


def finish(ax, ylabel):
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)


def equivalent_mass(d):
    """The mass that explains the Z acceleration without the Z wind: from (39),
    Zdd + g = c b u1 / m - dist_z, so the mass the estimator's model (33) sees is
    m (Zdd + g + dist_z) / (Zdd + g), with Zdd the period's mean acceleration."""
    out = []
    vz, m, dz = d["vz_mps"], d["mass_true_kg"], d["dist_z_true_mps2"]
    for k in range(len(vz) - 1):
        s = (vz[k + 1] - vz[k]) / TS_S + G_MPS2
        out.append(m[k] * (s + dz[k]) / s if abs(s) > 1.0 else float("nan"))
    return out


def plot_mass(plt, d, out, title):
    fig, ax = plt.subplots(figsize=(8, 4.2))
    t = d["t_s"]
    ax.plot(t, d["mass_true_kg"], label="true mass", **TRUE_STYLE)
    t_est = [x for x, v in zip(t, d["mass_est_kg"]) if v is not None]
    est = [v for v in d["mass_est_kg"] if v is not None]
    ax.plot(t_est, est, label="neural estimate", **EST_STYLE)
    onset_line(ax, "payload change, t = 4 s")
    ax.axvspan(0.0, 2.0, color="0.9", label="data collection (nominal mass used)")
    ax.set_xlabel("time t [s]")
    ax.set_xlim(t[0], t[-1])
    finish(ax, "mass [kg]")
    ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def trailing_mean(t, v, window_s):
    """Trailing mean over the last window_s (NaN samples skipped): the per-period wind noise
    (10 dB SNR) makes the raw traces too dense to compare by eye. Trailing rather than
    centred, so that nothing appears to change before the wind step does."""
    n = int(round(window_s / TS_S))
    out = []
    for k in range(len(v)):
        seg = [x for x in v[max(0, k - n + 1):k + 1] if not math.isnan(x)]
        out.append(sum(seg) / len(seg) if seg else float("nan"))
    return t[:len(out)], out


def plot_pair(ax, t, true, t_est, est, true_label, est_label, true_color="tab:blue"):
    """Raw per-tick traces, faint, under their trailing means."""
    ax.plot(t, true, color=true_color, linewidth=0.5, alpha=0.35)
    ax.plot(t_est, est, color="tab:red", linewidth=0.5, alpha=0.35)
    ax.plot(*trailing_mean(t, true, MEAN_WINDOW_S), color=true_color, linewidth=1.8,
            label=true_label)
    ax.plot(*trailing_mean(t_est, est, MEAN_WINDOW_S), color="tab:red", linewidth=1.4,
            label=est_label)


MEAN_WINDOW_S = 0.5


def plot_wind(plt, d, out, title):
    fig, axes = plt.subplots(3, 1, figsize=(8, 8.4), sharex=True)
    t = d["t_s"]
    keep = [k for k, v in enumerate(d["mass_est_kg"]) if v is not None]
    t_est = [t[k] for k in keep]
    for ax, axis in zip(axes[:2], ("x", "y")):
        plot_pair(ax, t, d[f"dist_{axis}_true_mps2"], t_est,
                  [d[f"dist_{axis}_est_mps2"][k] for k in keep],
                  f"true dist{axis.upper()}", "neural estimate")
        onset_line(ax, "wind step, t = 4 s")
        finish(ax, f"wind disturbance {axis.upper()} [m/s²]")
    ax = axes[2]
    ax.plot(t, d["mass_true_kg"], label="true mass", **TRUE_STYLE)
    m_eq = equivalent_mass(d)
    plot_pair(ax, t[:len(m_eq)], m_eq, t_est, [d["mass_est_kg"][k] for k in keep],
              "mass equivalent of the Z wind, m (Zdd+g+distZ)/(Zdd+g)", "neural mass estimate",
              true_color="tab:cyan")
    onset_line(ax, "wind step, t = 4 s")
    finish(ax, "mass [kg]")
    ax.set_ylim(0.0, 2.0)
    ax.set_xlabel("time t [s]  (thin: per tick; thick: mean over the last 0.5 s)")
    ax.set_xlim(t[0], t[-1])
    axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def stats(d, t_from, t_to):
    """The numbers docs/figures.md quotes, over the ticks with t_from <= t <= t_to: means of
    truth and estimate, |estimate - truth| of the mass, and the time from which the mass
    estimate stays within 1 % of the truth to the end of the window."""
    t = d["t_s"]
    ks = [k for k in range(len(t)) if t_from <= t[k] <= t_to and d["mass_est_kg"][k] is not None]
    if not ks:
        raise CsvError(f"no ticks with estimates between {t_from} s and {t_to} s")
    mean = lambda col: sum(d[col][k] for k in ks) / len(ks)
    err = [abs(d["mass_est_kg"][k] - d["mass_true_kg"][k]) for k in ks]
    settle = None
    for k, e in reversed(list(zip(ks, err))):
        if e > 0.01 * d["mass_true_kg"][k]:
            break
        settle = t[k]
    out = {"from_s": t[ks[0]], "to_s": t[ks[-1]], "ticks": len(ks),
           "mass_true_mean_kg": mean("mass_true_kg"), "mass_est_mean_kg": mean("mass_est_kg"),
           "mass_abs_err_mean_kg": sum(err) / len(err), "mass_abs_err_max_kg": max(err),
           "mass_within_1pct_from_s": settle}
    if "dist_x_true_mps2" in d:
        for col in ("dist_x_true_mps2", "dist_x_est_mps2", "dist_y_true_mps2",
                    "dist_y_est_mps2", "dist_z_true_mps2"):
            out[col.replace("_mps2", "_mean_mps2")] = mean(col)
        m_eq = equivalent_mass(d)
        vals = [m_eq[k] for k in ks if k < len(m_eq) and not math.isnan(m_eq[k])]
        out["mass_equivalent_mean_kg"] = sum(vals) / len(vals) if vals else None
    return out


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("kind", choices=["mass", "wind", "stats"],
                   help="mass or wind: a figure; stats: print the numbers as JSON")
    p.add_argument("csv", help="flight CSV written by windhover-sim --csv")
    p.add_argument("out", nargs="?", help="PNG file to write (mass, wind)")
    p.add_argument("--title", default=None, help="figure title")
    p.add_argument("--from", dest="t_from", type=float, default=0.0, help="stats: from t [s]")
    p.add_argument("--to", dest="t_to", type=float, default=math.inf, help="stats: to t [s]")
    a = p.parse_args(argv)
    if a.kind != "stats" and a.out is None:
        p.error(f"{a.kind}: the PNG file to write is missing")
    try:
        if a.kind == "stats":
            d = read_flight(a.csv, WIND_COLUMNS)
            print(json.dumps(stats(d, a.t_from, a.t_to)))
            return 0
        d = read_flight(a.csv, MASS_COLUMNS if a.kind == "mass" else WIND_COLUMNS)
    except CsvError as e:
        print(f"plot_estimates: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")  # files only, no display
        import matplotlib.pyplot as plt
    except ImportError:
        print("plot_estimates: matplotlib missing: install Debian's python3-matplotlib "
              "(tools/setup-deps.sh) and run with /usr/bin/python3", file=sys.stderr)
        return 3
    title = a.title or ("Estimated vs true mass" if a.kind == "mass"
                        else "Wind disturbance and mass estimates")
    try:
        (plot_mass if a.kind == "mass" else plot_wind)(plt, d, a.out, title)
    except OSError as e:
        print(f"plot_estimates: {a.out}: cannot write: {e.strerror}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
