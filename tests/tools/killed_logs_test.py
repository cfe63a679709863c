#!/usr/bin/env python3
"""A flight killed with SIGKILL mid-run: its logs are whole up to their last complete line and
their readers say that they were cut, never fail on the partial line; and nothing is passed off
as complete (windhover-sim writes FILE.partial-PID and renames it only when the flight ends).

  killed_logs_test.py SIM REPLAY TRAIN
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

sim, replay, train = sys.argv[1:4]
failures = 0


def check(ok, what):
    global failures
    print(("ok   " if ok else "FAIL ") + what)
    failures += 0 if ok else 1


with tempfile.TemporaryDirectory() as d:
    trace = os.path.join(d, "flight.log")
    csv = os.path.join(d, "flight.csv")
    p = subprocess.Popen([sim, "--duration", "3600", "--trace", trace, "--csv", csv],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    partial_trace = f"{trace}.partial-{p.pid}"
    partial_csv = f"{csv}.partial-{p.pid}"
    # Until both logs hold a few hundred kilobytes (thousands of ticks), however slow the host.
    give_up = time.monotonic() + 120
    while time.monotonic() < give_up and p.poll() is None:
        if all(os.path.exists(f) and os.path.getsize(f) > 400_000 for f in (partial_trace, partial_csv)):
            break
        time.sleep(0.02)
    check(p.poll() is None, "windhover-sim still flying when killed")
    p.send_signal(signal.SIGKILL)
    p.wait()
    check(p.returncode == -signal.SIGKILL, f"killed by SIGKILL (status {p.returncode})")
    check(not os.path.exists(trace) and not os.path.exists(csv),
          "no log under its final name: a cut log is not passed off as complete")
    check(os.path.exists(partial_trace) and os.path.exists(partial_csv), "the partial logs are kept")

    with open(partial_trace, "rb") as f:
        t = f.read()
    with open(partial_csv, "rb") as f:
        c = f.read()
    trace_cut = not t.endswith(b"\n")
    csv_cut = not c.endswith(b"\n")
    nl = b"\n"
    print(f"     trace {len(t)} bytes ({t.count(nl)} lines, cut mid-line: {trace_cut}); "
          f"csv {len(c)} bytes ({c.count(nl)} lines, cut mid-line: {csv_cut})")

    # The candump log: replayed through the firmware up to its last whole line.
    r = subprocess.run([replay, "--json", partial_trace], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"windhover-replay reads the cut trace (exit {r.returncode}): {r.stderr.strip()[:300]}")
    if trace_cut:
        check(r.stderr.count("the log was cut") == 1,
              f"windhover-replay says once that the trace was cut: {r.stderr.strip()[:300]!r}")
    # The same trace cut mid-line for certain (the kill may have fallen between two lines).
    cut_trace = os.path.join(d, "cut.log")
    with open(cut_trace, "wb") as f:
        f.write(t if trace_cut else t[:-3])
    r = subprocess.run([replay, "--json", cut_trace], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0, f"windhover-replay reads a trace cut mid-line (exit {r.returncode})")
    check(r.stderr.count("the log was cut") == 1,
          f"windhover-replay says once that it was cut: {r.stderr.strip()[:300]!r}")
    # The CSV: trained on up to its last whole row.
    w = os.path.join(d, "w.json")
    r = subprocess.run([train, partial_csv, "-o", w], capture_output=True, text=True, timeout=600)
    check(r.returncode == 0 and os.path.exists(w),
          f"windhover-train reads the cut CSV (exit {r.returncode}): {r.stderr.strip()[:300]}")
    if csv_cut:
        check("cut short" in r.stderr, "windhover-train says the CSV was cut")
    rows = c.count(b"\n") - 1  # whole data rows (the header is the first line)
    check(f"using the {rows} rows" in r.stderr or not csv_cut, f"it uses the {rows} whole rows")

print(f"{failures} failed")
sys.exit(1 if failures else 0)
