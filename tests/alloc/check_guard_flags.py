#!/usr/bin/env python3
"""Eigen's no-malloc guard is compiled into the estimators' own objects.

check_guard_flags.py COMPILE_COMMANDS DIR...: every object compiled from a source under one of
the DIRs (relative to the source tree, e.g. firmware/estimation/) has EIGEN_RUNTIME_NO_MALLOC
defined (the last -D/-U of it is -D) and NDEBUG not defined (Eigen's check is an assertion), and
each DIR has at least one such object. The guard test (test_eigen_no_malloc.cpp) links those
objects, so this is what makes its 10 000 guarded ticks mean something.
"""
import json
import shlex
import sys


def last_setting(args, macro):
    """'D', 'U' or None: the last -D/-U of the macro on the command line."""
    state = None
    for i, a in enumerate(args):
        for flag in ("-D", "-U"):
            value = None
            if a == flag and i + 1 < len(args):
                value = args[i + 1]
            elif a.startswith(flag) and len(a) > 2:
                value = a[2:]
            if value is not None and value.split("=", 1)[0] == macro:
                state = flag[1]
    return state


def main():
    if len(sys.argv) < 3:
        print("usage: check_guard_flags.py COMPILE_COMMANDS DIR...", file=sys.stderr)
        return 2
    with open(sys.argv[1], encoding="utf-8") as f:
        commands = json.load(f)
    failures = 0
    for d in sys.argv[2:]:
        entries = [c for c in commands if "/" + d in c["file"]]
        if not entries:
            print(f"{d}: no object compiled from it", file=sys.stderr)
            failures += 1
            continue
        for c in entries:
            args = c["arguments"] if "arguments" in c else shlex.split(c["command"])
            if last_setting(args, "EIGEN_RUNTIME_NO_MALLOC") != "D":
                print(f"{c['file']}: EIGEN_RUNTIME_NO_MALLOC not defined", file=sys.stderr)
                failures += 1
            if last_setting(args, "NDEBUG") == "D":
                print(f"{c['file']}: NDEBUG defined, Eigen's check is off", file=sys.stderr)
                failures += 1
        print(f"{d}: {len(entries)} objects with Eigen's guard and assertions on")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
