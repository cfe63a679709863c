#!/usr/bin/python3
"""Plot the onboard EKF's estimate against the plant's truth from a windhover-navlog CSV: height,
vertical velocity (with the GNSS fixes at their time of validity), and the plant's roll and
pitch.

  plot_nav.py NAVLOG.csv OUT.png [--title T]

NAVLOG.csv is `windhover-navlog --sensors gnss ... --csv` (tools/lib/navlog/navlog_flight.cpp). A missing or
malformed file is refused with one line naming the file, line and cause, and exit code 2.
Run with Debian's /usr/bin/python3 and python3-matplotlib (tools/setup-deps.sh installs it).
"""

import argparse
import math
import sys

from flight_csv import CsvError, read_flight

COLUMNS = ["t_s", "z", "vz", "phi", "theta", "z_est", "vz_est", "phi_est", "theta_est", "sd_z", "sd_vz",
           "gnss_fresh", "gnss_t_valid_s", "gnss_z", "gnss_vz"]
TRUE_STYLE = {"color": "tab:blue", "linewidth": 1.6}
EST_STYLE = {"color": "tab:red", "linewidth": 1.0}
GNSS_STYLE = {"color": "0.25", "marker": ".", "markersize": 4, "linestyle": "none"}
RAD_TO_DEG = 180.0 / math.pi


def plot(plt, d, out, title):
    fig, axes = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
    t = d["t_s"]
    fixes = [k for k, f in enumerate(d["gnss_fresh"]) if f > 0.5]
    tg = [d["gnss_t_valid_s"][k] for k in fixes]
    panels = [("z", "height z [m]", 1.0, "gnss_z"), ("vz", "vertical velocity [m/s]", 1.0, "gnss_vz"),
              ("phi", "roll φ [deg]", RAD_TO_DEG, None), ("theta", "pitch θ [deg]", RAD_TO_DEG, None)]
    for ax, (key, label, scale, gnss) in zip(axes, panels):
        ax.plot(t, [v * scale for v in d[key]], label="truth", **TRUE_STYLE)
        ax.plot(t, [v * scale for v in d[key + "_est"]], label="EKF", **EST_STYLE)
        if gnss is not None:
            ax.plot(tg, [d[gnss][k] for k in fixes], label="GNSS fix (at its time of validity)", **GNSS_STYLE)
        ax.axvline(4.0, color="0.5", linestyle=":", linewidth=1.0, label="payload step (34)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=7)
    axes[-1].set_xlabel("t [s]")
    if title:
        axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("out")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    try:
        d = read_flight(a.csv, COLUMNS)
    except CsvError as e:
        print(f"plot_nav.py: {e}", file=sys.stderr)
        return 2
    import matplotlib
    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt
    plot(plt, d, a.out, a.title)
    return 0


if __name__ == "__main__":
    sys.exit(main())
