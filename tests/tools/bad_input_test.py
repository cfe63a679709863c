#!/usr/bin/env python3
"""Bad input to every windhover program (docs/cli.md).

    bad_input_test.py NAME=PATH ...   (one pair per built program, e.g. sim=build/bin/windhover-sim)

Each case runs one program with one bad input (an unknown flag, a non-numeric, NaN, empty or
out-of-range value, a missing, empty, binary or truncated input file, an output path in a
missing directory, a full disk on an output or on stdout) in a fresh working directory and
checks that it
  - exits non-zero and was not killed by a signal (a crash is exit >= 128 or a signal),
  - finishes within the timeout (no hang: NaN durations used to fly forever),
  - prints a short error on stderr (one line, plus at most CLI11's "Run with --help" hint;
    windhover-replay lists up to 8 malformed lines of a trace before its summary line) that
    names what was wrong (the flag, the value or the file),
  - leaves no file behind in its working directory (no partial output passed off as complete).
windhover-fc, windhover-plant, windhover-canbench and windhover-faultproxy must refuse bad flags before they touch the
bus: the cases use an interface that does not exist, so a case that reached the bus would name it
instead.
"""

import os
import shutil
import subprocess
import sys
import tempfile

TIMEOUT_S = 60
HINT = "Run with --help for more information."

failures = []
ran = 0


def check(name, exe, args, needle, work, inputs, stdout_path=None, want_exit=None, max_lines=1):
    """Runs exe args in a fresh directory under work; records a failure for each broken rule."""
    global ran
    ran += 1
    cwd = tempfile.mkdtemp(dir=work)
    label = f"{name} {' '.join(repr(a) if (a == '' or ' ' in a) else a for a in args)}"
    if stdout_path:
        label += f" > {stdout_path}"
    out = open(stdout_path, "wb") if stdout_path else subprocess.PIPE
    try:
        p = subprocess.run([exe] + args, cwd=cwd, stdout=out, stderr=subprocess.PIPE,
                           stdin=subprocess.DEVNULL, timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        failures.append(f"{label}: still running after {TIMEOUT_S} s (hang)")
        return
    finally:
        if stdout_path:
            out.close()
    err = p.stderr.decode(errors="replace")
    lines = [l for l in err.splitlines() if l.strip()]
    problems = []
    if p.returncode == 0:
        problems.append("exit 0")
    elif p.returncode < 0 or p.returncode >= 128:
        problems.append(f"crashed (exit {p.returncode})")
    elif want_exit is not None and p.returncode != want_exit:
        problems.append(f"exit {p.returncode}, expected {want_exit}")
    body = [l for l in lines if l.strip() != HINT]
    if not 1 <= len(body) <= max_lines:
        problems.append(f"{len(body)} error lines, expected {'1' if max_lines == 1 else f'1..{max_lines}'}")
    elif any(len(l) > 320 for l in body):
        problems.append("an error line longer than 320 characters")
    if needle.lower() not in err.lower():
        problems.append(f"error does not name {needle!r}")
    left = []
    for root, _, files in os.walk(cwd):
        left += [os.path.relpath(os.path.join(root, f), cwd) for f in files]
    if left:
        problems.append(f"left files behind: {', '.join(sorted(left))}")
    if problems:
        failures.append(f"{label}: {'; '.join(problems)}\n    stderr: {err.strip()[:400]!r}")


def main():
    progs = dict(a.split("=", 1) for a in sys.argv[1:])
    work = tempfile.mkdtemp(prefix="windhover-bad-input-")
    try:
        run_all(progs, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    print(f"{ran} cases over {len(progs)} programs, {len(failures)} failed")
    return 1 if failures or ran == 0 else 0


def run_all(progs, work):
    inp = os.path.join(work, "inputs")
    os.mkdir(inp)

    def make(name, data):
        path = os.path.join(inp, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    missing = os.path.join(inp, "no-such-file")
    empty = make("empty", b"")
    binary = make("binary", bytes(range(256)) * 8)
    bad_toml = make("truncated.toml", b'trajectory = "helical-lem')
    bad_json = make("truncated.json", b'{"format": "windhover-weights", "mass": [0.1, ')
    bad_trace = make("truncated.log", b"(0.000100) vcan0 100#0011223")
    missing_dir = "no-such-dir/out"  # relative to each case's directory
    no_bus = ["--iface", "nosuchcan9"]

    def c(name, args, needle, **kw):
        if name in progs:
            check(name, progs[name], args, needle, work, inp, **kw)

    # The flags every flying program takes (tools/lib/cli/scenario_cli.cpp).
    scenario_cases = [
        (["--no-such-flag"], "--no-such-flag"),
        (["--duration", "abc"], "not a number"),
        (["--duration", "nan"], "not a number"),
        (["--duration", "-5"], "--duration"),
        (["--duration", "1e99"], "--duration"),
        (["--duration", ""], "--duration"),
        (["--duration"], "--duration"),
        (["--seed", "-1"], "--seed"),
        (["--seed", "1e99"], "--seed"),
        (["--seed", "99999999999999999999999"], "--seed"),
        (["--seed", "abc"], "--seed"),
        (["--trajectory", ""], "--trajectory"),
        (["--trajectory", "circle-ish"], "--trajectory"),
        (["--fault", "drop:2"], "--fault"),
        (["--fault", ""], "--fault"),
        (["--plant-mass-scale", "inf"], "--plant-mass-scale"),
        (["--scenario", missing], missing),
        (["--scenario", empty], empty),
        (["--scenario", binary], binary),
        (["--scenario", bad_toml], bad_toml),
    ]
    for prog in ("sim", "pil", "fc", "plant"):
        extra = no_bus if prog in ("fc", "plant") else []
        for args, needle in scenario_cases:
            c(prog, extra + args, needle)

    # windhover-sim: inputs and outputs.
    neuro = ["--estimator", "neuro", "--duration", "0.1"]
    c("sim", ["--weights", missing] + neuro, missing)
    c("sim", ["--weights", empty] + neuro, empty)
    c("sim", ["--weights", binary] + neuro, binary)
    c("sim", ["--weights", bad_json] + neuro, bad_json)
    c("sim", ["--weights", missing], "--estimator neuro")
    c("sim", ["--csv", missing_dir + ".csv", "--duration", "0.1"], missing_dir + ".csv")
    c("sim", ["--csv", "", "--duration", "0.1"], "--csv")
    c("sim", ["--trace", missing_dir + ".log", "--duration", "0.1"], missing_dir + ".log")
    c("sim", ["--csv", ".", "--duration", "0.1"], "--csv")
    # A bad --save-weights path is refused before the flight: no CSV either.
    c("sim", ["--save-weights", missing_dir + ".json", "--csv", "flight.csv"] + neuro, missing_dir + ".json")
    if os.path.exists("/dev/full"):
        # A full disk names the file and leaves no other output (the trace is not published).
        c("sim", ["--csv", "/dev/full", "--trace", "trace.log", "--duration", "0.1"], "/dev/full")
        c("sim", ["--trace", "/dev/full", "--csv", "f.csv", "--duration", "0.1"], "/dev/full")
        c("sim", ["--json", "--duration", "0.1"], "standard output", stdout_path="/dev/full")
        c("sim", ["--duration", "0.1"], "standard output", stdout_path="/dev/full")

    # windhover-fc / windhover-plant: refused before the bus (which does not exist here).
    for prog in ("fc", "plant"):
        c(prog, no_bus + ["--start-timeout", "nan"], "--start-timeout")
        c(prog, no_bus + ["--start-timeout", "-5"], "--start-timeout")
        c(prog, no_bus + ["--rt-priority", "abc"], "--rt-priority")
        c(prog, no_bus + ["--mode", "fast"], "--mode")
        c(prog, no_bus + ["--log", missing_dir + ".log"], missing_dir + ".log")
    c("fc", no_bus + ["--idle-exit", "nan"], "--idle-exit")
    c("fc", no_bus + ["--weights", missing, "--estimator", "neuro"], missing)
    c("fc", no_bus + ["--weights", binary, "--estimator", "neuro"], binary)
    c("fc", no_bus + ["--weights", bad_json, "--estimator", "neuro"], bad_json)
    c("plant", no_bus + ["--step-timeout-ms", "nan"], "--step-timeout-ms")
    c("plant", no_bus + ["--linger-ms", "abc"], "--linger-ms")

    # windhover-pil: its own flags (the image is not started for any of these).
    c("pil", ["--icount", "11"], "--icount")
    c("pil", ["--tick-timeout", "nan"], "--tick-timeout")
    c("pil", ["--trace", missing_dir + ".log"], missing_dir + ".log")

    # windhover-campaign.
    small = ["--experiments", "undisturbed", "--estimators", "nominal", "--seeds", "1", "--duration", "0.1"]
    for args, needle in [
        (["--no-such-flag"], "--no-such-flag"),
        (["--duration", "nan"], "--duration"),
        (["--duration", "abc"], "--duration"),
        (["--duration", "-5"], "--duration"),
        (["--seeds", "-1"], "--seeds"),
        (["--seeds", "0"], "--seeds"),
        (["--seeds", "1e99"], "--seeds"),
        (["--jobs", "abc"], "--jobs"),
        (["--experiments", "no-such"], "no-such"),
        (["--estimators", ""], "--estimators"),
        (["--shard", "3/2"], "--shard"),
        ([missing], missing),
        ([empty], empty),
        ([binary], binary),
        ([bad_toml], bad_toml),
        (["--merge", missing], missing),
        (["--plant-mass-scale", "nan"], "--plant-mass-scale"),
    ]:
        c("campaign", args, needle)
    c("campaign", small + ["--out", os.path.join(empty, "out")], empty)
    if os.path.exists("/dev/full"):
        c("campaign", small, "standard output", stdout_path="/dev/full")
        c("campaign", small + ["--json"], "standard output", stdout_path="/dev/full")

    # windhover-faults.
    for args, needle in [
        (["--no-such-flag"], "--no-such-flag"),
        (["--duration", "nan"], "--duration"),
        (["--duration", "abc"], "--duration"),
        (["--seeds", "-1"], "--seeds"),
        (["--seeds", "abc"], "--seeds"),
        (["--faults", "bogus"], "bogus"),
        (["--trajectories", "bogus"], "bogus"),
        (["--estimator", ""], "--estimator"),
    ]:
        c("faults", args, needle)

    # windhover-train: a short recorded flight to train on (windhover-sim --csv).
    flight = os.path.join(inp, "flight.csv")
    if "sim" in progs:
        subprocess.run([progs["sim"], "--duration", "3", "--csv", flight], check=True,
                       stdout=subprocess.DEVNULL, timeout=TIMEOUT_S)
    else:
        flight = missing
    with open(flight, "rb") if os.path.exists(flight) else open(empty, "rb") as f:
        head = f.read(4000)
    # The header and half a row: a log cut before its first whole row. (A cut log with whole
    # rows is read up to them and said to be cut: killed_logs_test.py.)
    first_nl = head.find(b"\n")
    cut = make("cut.csv", head[: head.find(b",", first_nl + 30)])
    header_only = make("header.csv", head.split(b"\n", 1)[0] + b"\n")
    for args, needle in [
        ([], "flights"),
        ([flight], "--out"),
        (["", "-o", "w.json"], "flights"),
        ([missing, "-o", "w.json"], missing),
        ([empty, "-o", "w.json"], empty),
        ([binary, "-o", "w.json"], binary),
        ([cut, "-o", "w.json"], cut),
        ([header_only, "-o", "w.json"], "data rows"),
        ([flight, "-o", missing_dir + ".json"], missing_dir + ".json"),
        ([flight, "-o", ""], "--out"),
        ([flight, "-o", "w.json", "--from", "nan"], "--from"),
        ([flight, "-o", "w.json", "--to", "nan"], "--to"),
        ([flight, "-o", "w.json", "--from", "10", "--to", "2"], "later than --from"),
        ([flight, "-o", "w.json", "--from", "-1"], "--from"),
        ([flight, "-o", "w.json", "--seed", "-1"], "--seed"),
        ([flight, "-o", "w.json", "--seed", "1e99"], "--seed"),
        ([flight, "-o", "w.json", "--epochs", "abc"], "--epochs"),
        ([flight, "-o", "w.json", "--epochs", "0"], "--epochs"),
        ([flight, "-o", "w.json", "--no-such-flag"], "--no-such-flag"),
    ]:
        c("train", args, needle)

    # windhover-replay (exit 2: the trace or the command line is bad).
    for args, needle in [
        ([], "TRACE"),
        ([missing], missing),
        ([empty], empty),
        ([binary], binary),
        ([bad_trace], bad_trace),
        ([""], "TRACE"),
        ([empty, "--no-such-flag"], "--no-such-flag"),
        ([empty, "--from", "nan"], "--from"),
        ([empty, "--to", "abc"], "--to"),
        ([empty, "--tolerance", "-1"], "--tolerance"),
        ([empty, "--ticks", "sometimes"], "--ticks"),
        ([empty, "--target", "z80"], "--target"),
        ([empty, "--tick-timeout", "nan"], "--tick-timeout"),
    ]:
        # A malformed trace: its bad lines (at most 8, then a count) and a summary line. A
        # refused command line exits with CLI11's code (docs/cli.md), a bad trace 2.
        c("replay", args, needle, want_exit=2 if args and args[0] != empty and args[0] != "" else None, max_lines=10)
    if "sim" in progs:
        trace = os.path.join(inp, "flight.log")
        subprocess.run([progs["sim"], "--duration", "0.2", "--trace", trace], check=True,
                       stdout=subprocess.DEVNULL, timeout=TIMEOUT_S)
        c("replay", [trace, "--plant-side", missing_dir + ".log"], missing_dir + ".log", want_exit=2)
        if os.path.exists("/dev/full"):
            c("replay", [trace, "--json"], "standard output", stdout_path="/dev/full", want_exit=2)

    # windhover-wcet.
    for args, needle in [
        (["--no-such-flag"], "--no-such-flag"),
        (["--ticks", "abc"], "--ticks"),
        (["--ticks", "0"], "--ticks"),
        (["--ticks", "-5"], "--ticks"),
        (["--episodes", "1e99"], "--episodes"),
        (["--target", "z80"], "--target"),
        (["--ticks", "100", "--histogram", missing_dir + ".csv"], missing_dir + ".csv"),
    ]:
        c("wcet", args, needle)

    # windhover-qformat: --check / --update FILE (its marked block, docs/fixed-point.md).
    for args, needle in [
        (["--no-such-flag"], "--no-such-flag"),
        (["extra"], "extra"),
        (["--check"], "--check"),
        (["--check", ""], "--check"),
        (["--update", ""], "--update"),
        (["--check", missing], missing),
        (["--update", missing], missing),
        (["--check", inp], inp),
        (["--check", empty], empty),
        (["--check", binary], binary),
        (["--update", binary], binary),
        (["--check", empty, "--update", empty], "--update"),
    ]:
        c("qformat", args, needle)
    if os.path.exists("/dev/full"):
        c("qformat", [], "standard output", stdout_path="/dev/full")

    # windhover-canbench: every bad flag is refused before a socket is opened (the interface
    # does not exist, and this kernel may have no SocketCAN at all: a case that reached the
    # socket would name those instead). Its run-time failures (a full standard output, a lost
    # echo process) need a CAN interface: tests/vcan.
    for args, needle in [
        (["--no-such-flag"], "--no-such-flag"),
        (["extra"], "extra"),
        (["--rounds", "abc"], "--rounds"),
        (["--rounds", "0"], "--rounds"),
        (["--rounds", "-1"], "--rounds"),
        (["--rounds", "1e99"], "--rounds"),
        (["--rounds", ""], "--rounds"),
        (["--frames", "nan"], "--frames"),
        (["--frames", "0"], "--frames"),
        (["--frames", "99999999999999999999999"], "--frames"),
        (["--warmup", "-1"], "--warmup"),
        (["--warmup", "0x10"], "--warmup"),
        (["--warmup"], "--warmup"),
        (["--iface"], "--iface"),
    ]:
        c("canbench", no_bus + args, needle)
    # A bad interface name is refused before any socket call.
    c("canbench", ["--iface", ""], "interface name")
    c("canbench", ["--iface", "a" * 16], "interface name")

    # windhover-faultproxy: bad flags are refused before a socket is opened (the interfaces do
    # not exist); a missing interface is named with its flag.
    proxy = ["--fc-iface", "nosuchcan8", "--plant-iface", "nosuchcan9"]
    for args, needle in [
        (proxy + ["--no-such-flag"], "--no-such-flag"),
        (proxy + ["extra"], "extra"),
        (["--plant-iface", "nosuchcan9"], "--fc-iface"),
        (["--fc-iface", "nosuchcan8"], "--plant-iface"),
        (["--fc-iface", "nosuchcan8", "--plant-iface", "nosuchcan8"], "nosuchcan8"),
        (["--fc-iface", "", "--plant-iface", "nosuchcan9"], "interface name"),
        (proxy + ["--fault", "drop:2"], "--fault"),
        (proxy + ["--fault", "burst@5"], "--fault"),
        (proxy + ["--fault", ""], "--fault"),
        (proxy + ["--seed", "abc"], "--seed"),
        (proxy + ["--seed", "-1"], "--seed"),
        (proxy + ["--seed", "1e99"], "--seed"),
        (proxy + ["--idle-exit", "nan"], "--idle-exit"),
        (proxy + ["--start-timeout", "-5"], "--start-timeout"),
        (proxy + ["--mode", "fast"], "--mode"),
    ]:
        c("faultproxy", args, needle)
    c("faultproxy", proxy, "--fc-iface", want_exit=2)  # the interface is missing
    c("faultproxy", ["--fc-iface", "a" * 16, "--plant-iface", "nosuchcan9"], "interface name", want_exit=2)


if __name__ == "__main__":
    sys.exit(main())
