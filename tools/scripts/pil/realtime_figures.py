#!/usr/bin/python3
"""Figures of a real-time PIL run from its per-tick file (windhover-pil --realtime --ticks-csv):

  realtime_figures.py TICKS.csv OUTPREFIX [--title T] [--period-ms P]
      OUTPREFIX_latency.png  histogram of the time from each SysTick interrupt to the
                             RawCommand's last UART byte (the image's stamps, 40 ns counts),
                             and of the interrupt-to-step-start dispatch
      OUTPREFIX_jitter.png   the tick's jitter: the spacing of successive interrupts on the
                             host's clock minus Ts (each interrupt placed at its command's
                             arrival minus the stamped latency), and the latency per tick

A missing or malformed file is refused with one line and exit code 2. The images are
deterministic (no dates in the metadata). Debian's /usr/bin/python3 with python3-matplotlib.
"""

import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SAVE = {"dpi": 110, "metadata": {"Software": None, "Creation Time": None}}
TS_S = 0.01  # the flight's period: tick n is flight time n Ts
COLUMNS = ["tick", "stamped", "command_latency_us", "dispatch_us", "arrival_ms", "interrupt_ms",
           "at_plant", "boundary_late_us"]


def read_ticks(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"realtime_figures: {path}: {e.strerror}")
    if not rows or any(c not in rows[0] for c in COLUMNS):
        sys.exit(f"realtime_figures: {path}: not a --ticks-csv file (columns {','.join(COLUMNS)})")
    ticks = []
    for line, r in enumerate(rows, start=2):
        try:
            if r["stamped"] == "1":
                ticks.append((int(r["tick"]), float(r["command_latency_us"]), float(r["dispatch_us"]),
                              float(r["interrupt_ms"])))
        except ValueError:
            sys.exit(f"realtime_figures: {path}:{line}: a malformed row")
    if not ticks:
        sys.exit(f"realtime_figures: {path}: no stamped tick")
    return ticks, len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("ticks")
    ap.add_argument("prefix")
    ap.add_argument("--title", default="real-time PIL")
    ap.add_argument("--period-ms", type=float, default=10.0, help="the SysTick's period (--time-scale x Ts)")
    a = ap.parse_args()
    period_ms = a.period_ms
    ticks, total = read_ticks(a.ticks)
    latency = [t[1] for t in ticks]
    dispatch = [t[2] for t in ticks]

    fig, ax = plt.subplots(figsize=(7, 4))
    top = max(latency)
    bins = [top * i / 60 for i in range(61)] if top > 0 else 1
    ax.hist(latency, bins=bins, color="tab:blue", alpha=0.8, label="interrupt to the RawCommand's last byte")
    ax.hist(dispatch, bins=bins, color="tab:orange", alpha=0.6, label="interrupt to the step's start")
    ax.set_yscale("log")
    ax.set_xlabel("time after the SysTick interrupt [µs] (image's SysTick counter, 40 ns)")
    ax.set_ylabel("ticks")
    ax.set_title(f"{a.title}: {len(ticks)} of {total} ticks stamped, SysTick period {period_ms:g} ms")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f"{a.prefix}_latency.png", **SAVE)
    plt.close(fig)

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    pairs = [(b[0], (b[3] - p[3] - period_ms) * 1e3) for p, b in zip(ticks, ticks[1:]) if b[0] == p[0] + 1]
    ax1.plot([p[0] * TS_S for p in pairs], [p[1] for p in pairs], ".", ms=2, color="tab:blue")
    ax1.set_ylabel("interrupt spacing - period [µs]\n(host clock)")
    ax1.set_title(f"{a.title}: the tick's jitter")
    ax2.plot([t[0] * TS_S for t in ticks], latency, ".", ms=2, color="tab:red")
    ax2.set_ylabel("interrupt to last byte [µs]")
    ax2.set_xlabel("flight time [s]")
    fig.tight_layout()
    fig.savefig(f"{a.prefix}_jitter.png", **SAVE)
    plt.close(fig)


if __name__ == "__main__":
    main()
