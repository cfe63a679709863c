#!/usr/bin/python3
"""Figures of any flight from its windhover-sim CSV, and comparisons across flights.

  plot_run.py run FLIGHT.csv OUTPREFIX [--title T] [--omega-max W] [--kinds K,...]
      writes OUTPREFIX_<kind>.png for each kind:
        path3d     3-D path against the reference
        xyz        x, y, z against the reference over time
        error      tracking error per axis and Euclidean (24) over time
        estimates  estimated against true mass and disturbance X, Y (true Z beside)
        rotors     rotor speeds, the speed limit and the ticks at it
  plot_run.py compare OUT.png --what KIND LABEL=FLIGHT.csv [LABEL=FLIGHT.csv ...] [--title T]
      one plot with every flight (e.g. nominal, neuro, oracle): KIND is path3d, error, xyz,
      mass or wind.

FLIGHT.csv is the per-tick log of `windhover-sim --csv` (tools/lib/io/csv_log.cpp). A missing or
malformed file is refused with one line naming the file, line and cause, and exit code 2.
The images are deterministic (no dates in the metadata). Debian's /usr/bin/python3 with
python3-matplotlib (tools/setup-deps.sh).
"""

import argparse
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from flight_csv import CsvError, read_flight  # noqa: E402

KINDS = ["path3d", "xyz", "error", "estimates", "rotors"]
COMPARE = ["path3d", "error", "xyz", "mass", "wind"]
PALETTE = ["tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:cyan"]
REF_STYLE = {"color": "black", "linewidth": 1.0, "linestyle": "--"}
# The columns a run's figures read.
NEEDED = ["t_s", "x_m", "y_m", "z_m", "ref_x_m", "ref_y_m", "ref_z_m", "omega1_radps",
          "omega2_radps", "omega3_radps", "omega4_radps", "mass_true_kg", "mass_est_kg",
          "dist_x_true_mps2", "dist_x_est_mps2", "dist_y_true_mps2", "dist_y_est_mps2",
          "dist_z_true_mps2"]
SAVE = {"dpi": 110, "metadata": {"Software": None, "Creation Time": None}}


def read_run(path):
    d = read_flight(path, NEEDED)
    if any(v is None for c in ("t_s", "x_m", "y_m", "z_m", "ref_x_m", "ref_y_m", "ref_z_m")
           for v in d[c]):
        raise CsvError(f"{path}: empty state or reference cell")
    return d


def errors(d):
    ex = [a - b for a, b in zip(d["x_m"], d["ref_x_m"])]
    ey = [a - b for a, b in zip(d["y_m"], d["ref_y_m"])]
    ez = [a - b for a, b in zip(d["z_m"], d["ref_z_m"])]
    et = [math.sqrt(a * a + b * b + c * c) for a, b, c in zip(ex, ey, ez)]
    return ex, ey, ez, et


def pairs(t, v):
    """(t, v) without the samples where v is empty."""
    tt = [a for a, b in zip(t, v) if b is not None]
    vv = [b for b in v if b is not None]
    return tt, vv


def finish(fig, out, title):
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, **SAVE)
    plt.close(fig)


def axes3d(fig):
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    return ax


def plot_path3d(flights, out, title):
    fig = plt.figure(figsize=(6.4, 5.6))
    ax = axes3d(fig)
    d0 = flights[0][1]
    ax.plot(d0["ref_x_m"], d0["ref_y_m"], d0["ref_z_m"], label="reference", **REF_STYLE)
    for i, (label, d) in enumerate(flights):
        ax.plot(d["x_m"], d["y_m"], d["z_m"], color=PALETTE[i % len(PALETTE)], linewidth=1.2, label=label)
    ax.legend(loc="upper left", fontsize=8)
    finish(fig, out, title)


def plot_xyz(flights, out, title):
    fig, axs = plt.subplots(3, 1, figsize=(7.0, 6.4), sharex=True)
    d0 = flights[0][1]
    for k, (axis, ax) in enumerate(zip("xyz", axs)):
        ax.plot(d0["t_s"], d0[f"ref_{axis}_m"], label="reference", **REF_STYLE)
        for i, (label, d) in enumerate(flights):
            ax.plot(d["t_s"], d[f"{axis}_m"], color=PALETTE[i % len(PALETTE)], linewidth=1.1, label=label)
        ax.set_ylabel(f"{axis} [m]")
        ax.grid(True, alpha=0.3)
        if k == 0:
            ax.legend(fontsize=8, ncol=4)
    axs[-1].set_xlabel("t [s]")
    finish(fig, out, title)


def plot_error(flights, out, title):
    single = len(flights) == 1
    fig, axs = plt.subplots(4 if single else 1, 1, figsize=(7.0, 6.4 if single else 3.6), sharex=True,
                            squeeze=False)
    axs = [a[0] for a in axs]
    for i, (label, d) in enumerate(flights):
        ex, ey, ez, et = errors(d)
        color = PALETTE[i % len(PALETTE)]
        if single:
            for ax, e, name in zip(axs, (ex, ey, ez, et), ("e_x", "e_y", "e_z", "|e| (24)")):
                ax.plot(d["t_s"], e, color=color, linewidth=1.0)
                ax.set_ylabel(f"{name} [m]")
                ax.grid(True, alpha=0.3)
        else:
            mean = sum(et) / len(et)
            axs[0].plot(d["t_s"], et, color=color, linewidth=1.1, label=f"{label} (MSE_T {mean:.4f} m)")
    if not single:
        axs[0].set_ylabel("|e| (24) [m]")
        axs[0].grid(True, alpha=0.3)
        axs[0].legend(fontsize=8)
    axs[-1].set_xlabel("t [s]")
    finish(fig, out, title)


def plot_estimates(flights, out, title, what="all"):
    panels = []
    if what in ("all", "mass"):
        panels.append(("mass_true_kg", "mass_est_kg", "mass [kg]"))
    if what in ("all", "wind"):
        panels.append(("dist_x_true_mps2", "dist_x_est_mps2", "dist_w X [m/s²]"))
        panels.append(("dist_y_true_mps2", "dist_y_est_mps2", "dist_w Y [m/s²]"))
    fig, axs = plt.subplots(len(panels) + (1 if what == "all" else 0), 1, figsize=(7.0, 2.1 * (len(panels) + 1)),
                            sharex=True, squeeze=False)
    axs = [a[0] for a in axs]
    d0 = flights[0][1]
    for ax, (true_col, est_col, ylabel) in zip(axs, panels):
        ax.plot(d0["t_s"], d0[true_col], color="tab:blue", linewidth=1.6, label="true")
        for i, (label, d) in enumerate(flights):
            t, v = pairs(d["t_s"], d[est_col])
            ax.plot(t, v, color=PALETTE[i % len(PALETTE)], linewidth=0.9, label=f"estimate ({label})")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axs[0].legend(fontsize=8, ncol=2)
    if what == "all":
        ax = axs[-1]
        ax.plot(d0["t_s"], d0["dist_z_true_mps2"], color="tab:blue", linewidth=1.2, label="true (no estimator on Z)")
        ax.set_ylabel("dist_w Z [m/s²]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axs[-1].set_xlabel("t [s]")
    finish(fig, out, title)


def plot_rotors(flights, out, title, omega_max):
    label, d = flights[0]
    fig, ax = plt.subplots(1, 1, figsize=(7.0, 3.8))
    at_limit = 0
    for r in range(4):
        t, w = pairs(d["t_s"], d[f"omega{r + 1}_radps"])
        ax.plot(t, w, linewidth=0.9, label=f"ω{r + 1}")
        at_limit += sum(1 for v in w if abs(v) >= omega_max * (1 - 1e-9))
    ax.axhline(omega_max, color="black", linewidth=0.8, linestyle=":", label=f"limit ±{omega_max:g} rad/s")
    ax.axhline(-omega_max, color="black", linewidth=0.8, linestyle=":")
    ax.set_ylabel("rotor speed [rad/s]")
    ax.set_xlabel("t [s]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, ncol=5, title=f"{at_limit} rotor-samples at the limit", title_fontsize=8)
    finish(fig, out, title)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("csv")
    r.add_argument("prefix")
    r.add_argument("--title", default="")
    r.add_argument("--omega-max", type=float, default=1000.0)
    r.add_argument("--kinds", default=",".join(KINDS))
    c = sub.add_parser("compare")
    c.add_argument("out")
    c.add_argument("flights", nargs="+", metavar="LABEL=FLIGHT.csv")
    c.add_argument("--what", choices=COMPARE, required=True)
    c.add_argument("--title", default="")
    a = p.parse_args(argv)
    plt.rcParams["svg.hashsalt"] = "windhover"
    try:
        if a.cmd == "run":
            kinds = a.kinds.split(",")
            bad = [k for k in kinds if k not in KINDS]
            if bad:
                raise CsvError(f"--kinds: unknown kind(s) {', '.join(bad)} (one of {', '.join(KINDS)})")
            flights = [("flight", read_run(a.csv))]
            for k in kinds:
                out = f"{a.prefix}_{k}.png"
                if k == "path3d":
                    plot_path3d(flights, out, a.title)
                elif k == "xyz":
                    plot_xyz(flights, out, a.title)
                elif k == "error":
                    plot_error(flights, out, a.title)
                elif k == "estimates":
                    plot_estimates(flights, out, a.title)
                else:
                    plot_rotors(flights, out, a.title, a.omega_max)
        else:
            flights = []
            for spec in a.flights:
                if "=" not in spec:
                    raise CsvError(f"{spec}: expected LABEL=FLIGHT.csv")
                label, path = spec.split("=", 1)
                flights.append((label, read_run(path)))
            if a.what == "path3d":
                plot_path3d(flights, a.out, a.title)
            elif a.what == "xyz":
                plot_xyz(flights, a.out, a.title)
            elif a.what == "error":
                plot_error(flights, a.out, a.title)
            else:
                plot_estimates(flights, a.out, a.title, a.what)
    except CsvError as e:
        print(f"plot_run.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
