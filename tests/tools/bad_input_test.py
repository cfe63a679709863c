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

import concurrent.futures
import hashlib
import os
import shutil
import subprocess
import sys
import tempfile
import threading

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bad_input_generated  # noqa: E402

TIMEOUT_S = 60
HINT = "Run with --help for more information."

failures = []
counts = {"ran": 0, "crashes": 0, "hangs": 0, "changed": 0, "left": 0}
lock = threading.Lock()
pool = concurrent.futures.ThreadPoolExecutor(max_workers=2)
pending = []


def digest(path):
    """What a file holds, to see that a case left its inputs as they were (sparse giants: size)."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    if not os.path.isfile(path):
        return ("not a file", st.st_mode)
    if st.st_size > 64 * 1024 * 1024:
        return ("size", st.st_size, st.st_mtime_ns)
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def check(name, exe, args, needle, work, inputs, stdout_path=None, want_exit=None, max_lines=1, want=None,
          label=None, timeout_s=TIMEOUT_S):
    """Queues one case: exe args in a fresh directory under work (run two at a time)."""
    pending.append(pool.submit(run_one, name, exe, args, needle, work, stdout_path,
                               want if want is not None else ((want_exit,) if want_exit is not None else None),
                               max_lines, label, timeout_s))


def run_one(name, exe, args, needle, work, stdout_path, want, max_lines, label, timeout_s):
    """Runs one case; records a failure for each broken rule."""
    cwd = tempfile.mkdtemp(dir=work)
    shown = f"{name} {' '.join(repr(a) if (a == '' or ' ' in a) else (a if len(a) < 80 else a[:40] + '...') for a in args)}"
    if label:
        shown = f"[{label}] " + shown
    if stdout_path:
        shown += f" > {stdout_path}"
    # Every file the case names that exists before it must be the same after it.
    named = [a for a in args if a and os.path.isabs(a) and os.path.isfile(a)]
    before = {a: digest(a) for a in named}
    out = open(stdout_path, "wb") if stdout_path else subprocess.PIPE
    problems = []
    try:
        p = subprocess.run([exe] + args, cwd=cwd, stdout=out, stderr=subprocess.PIPE,
                           stdin=subprocess.DEVNULL, timeout=timeout_s)
    except subprocess.TimeoutExpired:
        with lock:
            counts["ran"] += 1
            counts["hangs"] += 1
            failures.append(f"{shown}: still running after {timeout_s} s (hang)")
        shutil.rmtree(cwd, ignore_errors=True)
        return
    finally:
        if stdout_path:
            out.close()
    err = p.stderr.decode(errors="replace")
    lines = [l for l in err.splitlines() if l.strip()]
    crashed = p.returncode < 0 or p.returncode >= 128
    if p.returncode == 0:
        problems.append("exit 0")
    elif crashed:
        problems.append(f"crashed (exit {p.returncode})")
    elif want is not None and p.returncode not in want:
        problems.append(f"exit {p.returncode}, expected {' or '.join(map(str, want))}")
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
    changed = [a for a in named if digest(a) != before[a]]
    if changed:
        problems.append(f"changed its input {', '.join(changed)}")
    shutil.rmtree(cwd, ignore_errors=True)
    with lock:
        counts["ran"] += 1
        counts["crashes"] += crashed
        counts["left"] += bool(left)
        counts["changed"] += bool(changed)
        if problems:
            failures.append(f"{shown}: {'; '.join(problems)}\n    stderr: {err.strip()[:400]!r}")


def drain():
    while pending:
        pending.pop(0).result()


def main():
    progs = dict(a.split("=", 1) for a in sys.argv[1:])
    work = tempfile.mkdtemp(prefix="windhover-bad-input-")
    try:
        summary = run_all(progs, work)
    finally:
        drain()
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAIL:", f)
    if summary:
        flags = sum(v[0] for v in summary.values())
        gen = sum(v[1] for v in summary.values())
        print(f"generated: {gen} cases over {len(summary)} programs and {flags} flags "
              f"({', '.join(f'{k} {v[0]}/{v[1]}' for k, v in sorted(summary.items()))}: flags/cases)")
    print(f"{counts['ran']} cases over {len(progs)} programs, {len(failures)} failed; "
          f"{counts['crashes']} crashes, {counts['hangs']} hangs, {counts['changed']} inputs changed, "
          f"{counts['left']} with files left")
    return 1 if failures or counts["ran"] == 0 else 0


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
    c("faultproxy", ["--fc-iface", "a" * 16, "--plant-iface", "nosuchcan9"], "interface name", want_exit=105)


    drain()
    return run_findings_and_generated(progs, work, inp, make, c, flight, binary, empty)


def run_findings_and_generated(progs, work, inp, make, c, flight, binary, empty):
    """Issue 25's findings, each as a case that failed before its fix, then the generated suite."""
    trace = os.path.join(inp, "flight.log")
    if not os.path.exists(trace):
        trace = make("flight.log", b"")
    scenario = make("good.toml", b"windhover_scenario = 1\n")
    dotted = make("finding-dotted.toml", b"windhover_scenario = 1\n" + b"a." * 50000 + b"a = 1\n")
    deep = make("finding-deep.toml", b"windhover_scenario = 1\nx = " + b"[" * 50000 + b"]" * 50000 + b"\n")
    bad_toml = make("finding-bad.toml", b'windhover_scenario = 1\ntrajectory = "circle-ish"\n')
    no_bus = ["--iface", "nosuchcan9"]
    T = 20  # a finding that used to hang fails fast
    # Crashes: toml++'s recursion (SIGSEGV) in every program that reads scenarios; exit 2 everywhere.
    for prog, pre in [("sim", []), ("pil", []), ("fc", no_bus), ("plant", no_bus), ("wcet", []), ("replay", [trace])]:
        for f in (dotted, deep, bad_toml):
            c(prog, pre + ["--scenario", f], f, want=(2,), label="finding: scenario nesting / exit 2", timeout_s=T)
    for f in (dotted, deep, bad_toml):
        c("campaign", [f], f, want=(2,), label="finding: scenario nesting / exit 2", timeout_s=T)
    # windhover-wcet --evict-mib -1 or huge: std::length_error / bad_alloc.
    for v in ("-1", "99999999999999"):
        c("wcet", ["--cold-cache", "--evict-mib", v, "--ticks", "10"], "--evict-mib", want=(105,), label="finding: abort")
    # /dev/zero and /dev/urandom read forever (or until bad_alloc).
    c("campaign", ["/dev/zero"], "/dev/zero", want=(2,), label="finding: bad_alloc", timeout_s=T)
    for dev in ("/dev/zero", "/dev/urandom"):
        c("sim", ["--scenario", dev], dev, want=(2,), label="finding: hang", timeout_s=T)
        c("sim", ["--weights", dev, "--estimator", "neuro", "--duration", "0.1"], dev, want=(2,), label="finding: hang", timeout_s=T)
        c("qformat", ["--check", dev], dev, want=(2,), label="finding: hang", timeout_s=T)
        c("replay", [dev], dev, want=(2,), label="finding: hang", timeout_s=T)
    c("qformat", ["--update", "/dev/full"], "/dev/full", want=(2,), label="finding: hang", timeout_s=T)
    # Data destroyed: an output over an input, two outputs on one file.
    c("replay", [trace, "--plant-side", trace], "--plant-side", want=(2,), label="finding: input overwritten")
    c("train", ["-o", flight, flight], "--out", want=(2,), label="finding: input overwritten")
    c("sim", ["--csv", "X", "--save-weights", "X", "--estimator", "neuro", "--duration", "0.1"], "--save-weights",
      want=(2,), label="finding: output lost")
    # Reported late or wrongly: a directory as --csv after a 600 s flight; a failing stdout.
    c("sim", ["--duration", "600", "--csv", "/tmp"], "is a directory", want=(2,), label="finding: late", timeout_s=T)
    c("sim", ["--duration", "0.1", "--csv", "c.csv", "--trace", "t.log"], "standard output", want=(2,),
      stdout_path="/dev/full", label="finding: files left after a failing stdout")
    # Errors nobody saw.
    for args, needle in [(["--budget", "nan"], "--budget"), (["--cpu-mhz", "-1"], "--cpu-mhz"),
                         (["--latency-budget", "inf"], "--latency-budget"), (["--image", ""], "--image"),
                         (["--histogram", ""], "--histogram")]:
        c("wcet", args + ["--ticks", "10"], needle, want=(105,), label="finding: accepted")
    c("wcet", ["--ticks", "10"], "standard output", want=(2,), stdout_path="/dev/full", label="finding: exit 0")
    c("replay", ["--parse-only", trace], "standard output", want=(2,), stdout_path="/dev/full", label="finding")
    c("faults", ["--faults", "drop:0.1,,burst"], "--faults", want=(105,), label="finding: empty case skipped")
    # Floods instead of one line.
    garbage_elf = make("finding-garbage.elf", open(binary, "rb").read()[:4096])
    c("pil", ["--image", os.path.join(inp, "no-such.elf"), "--duration", "0.1"], "no-such.elf", want=(2,), label="finding: flood")
    c("pil", ["--image", garbage_elf, "--duration", "0.1"], garbage_elf, want=(2,), label="finding: flood")
    c("wcet", ["--target", "cortex-m7", "--image", garbage_elf, "--ticks", "10"], garbage_elf, want=(2,),
      label="finding: QEMU's registers")
    c("replay", [binary], binary, want=(2,), label="finding: ~100 lines")
    c("faultproxy", ["--bogus"], "--bogus", want=(109,), label="finding: names --fc-iface, not --bogus")
    drain()

    # The anomaly counters: a clean trace of windhover-sim's own reports none of them.
    if "replay" in progs and os.path.getsize(trace) > 0:
        import json
        p = subprocess.run([progs["replay"], "--json", trace], capture_output=True, timeout=TIMEOUT_S)
        try:
            anomalies = json.loads(p.stdout)["anomalies"]
        except (ValueError, KeyError):
            anomalies = {"no report": 1}
        nonzero = {k: v for k, v in anomalies.items() if isinstance(v, int) and v != 0}
        with lock:
            counts["ran"] += 1
            if p.returncode != 0 or nonzero:
                failures.append(f"[finding: counters] replay --json {trace}: exit {p.returncode}, anomalies {nonzero}")

    gen_inp = os.path.join(work, "generated-inputs")
    os.mkdir(gen_inp)

    def gmake(name, data):
        path = os.path.join(gen_inp, name)
        with open(path, "wb") as f:
            f.write(data)
        return path

    def run_case(group, prog, args, needle, want, label, stdout_path=None):
        check(prog, progs[prog], args, needle, work, gen_inp, stdout_path=stdout_path, want=want, label=label)

    before = {f: digest(os.path.join(gen_inp, f)) for f in os.listdir(gen_inp)}
    summary = bad_input_generated.generate(progs, gen_inp, gmake, run_case, flight, trace, scenario)
    drain()
    after = {f: digest(os.path.join(gen_inp, f)) for f in os.listdir(gen_inp)}
    created = sorted(set(after) - set(before) - {"deep-arrays.toml", "deep-tables.toml", "dotted-key.toml",
                                                  "deep-header.toml", "deep.json", "garbage.bin", "empty-file",
                                                  "huge-sparse", "fifo", "cut.toml", "cut.json", "cut.log",
                                                  "cut.csv", "cut.elf", "cut.md"})
    if created:
        failures.append(f"generated cases left files among the inputs: {', '.join(created)}")
    return summary



if __name__ == "__main__":
    sys.exit(main())
