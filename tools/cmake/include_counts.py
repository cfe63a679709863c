#!/usr/bin/env python3
"""How many of a build's non-test translation units reach Eigen, CLI11 and nlohmann-json.

Reads the headers every object depends on from the compiler's dependency data as Ninja keeps
it (`ninja -C BUILD -t deps`), so it counts what the compiler really opened, through every
chain of includes. Objects under tests/ (test suites, benchmarks, fuzz targets) are left out.
Run it on a built tree:

    python3 tools/cmake/include_counts.py build            # three lines
    python3 tools/cmake/include_counts.py build --json     # {"objects": N, "eigen3": ..., ...}
    python3 tools/cmake/include_counts.py build --list eigen3   # the objects that reach it

A tree that is configured but not built: --scan runs each object's compile command from
compile_commands.json with -M instead (the preprocessor alone, the same header lists).

An object that was never built has no dependency data: the script says how many it found, so
a half-built tree cannot pass unnoticed (exit status 1 when an object has none).
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys

# What a header's path contains when it belongs to the library.
LIBRARIES = {
    "eigen3": re.compile(r"/eigen3/"),
    "CLI11": re.compile(r"/CLI/"),
    # the library itself, not <nlohmann/json_fwd.hpp> (its forward declarations, a few lines)
    "nlohmann": re.compile(r"/nlohmann/json\.hpp$"),
}
OBJECT = re.compile(r"^(\S.*): #deps (\d+)")


def read_deps(build_dir):
    out = subprocess.run(["ninja", "-C", build_dir, "-t", "deps"], check=True,
                         capture_output=True, text=True).stdout
    deps, current = {}, None
    for line in out.splitlines():
        m = OBJECT.match(line)
        if m:
            current = m.group(1)
            deps[current] = []
        elif line.startswith("    ") and current is not None:
            deps[current].append(line.strip())
    return deps


def scan_deps(build_dir):
    """The headers of every object from its compile command run with -M (no build needed)."""
    with open(os.path.join(build_dir, "compile_commands.json")) as f:
        commands = json.load(f)
    deps = {}
    for c in commands:
        args = shlex.split(c["command"])
        obj, kept, skip = None, [], False
        for i, arg in enumerate(args):
            if skip:
                skip = False
                continue
            if arg in ("-o", "-MF", "-MT", "-MQ"):
                if arg == "-o":
                    obj = args[i + 1]
                skip = True
                continue
            if arg in ("-MD", "-MMD", "-c"):
                continue
            kept.append(arg)
        if obj is None:
            continue
        out = subprocess.run(kept + ["-M", "-MT", "x"], cwd=c["directory"], check=True,
                             capture_output=True, text=True).stdout
        deps[obj] = [os.path.normpath(os.path.join(c["directory"], h))
                     for h in out.replace("\\\n", " ").split()[1:]]
    return deps


def declared_objects(build_dir):
    out = subprocess.run(["ninja", "-C", build_dir, "-t", "targets", "all"], check=True,
                         capture_output=True, text=True).stdout
    return {t.split(":")[0] for t in out.splitlines() if t.split(":")[0].endswith(".o")}


def is_test_object(obj):
    return obj.startswith("tests/")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build", help="the Ninja build directory (e.g. build)")
    ap.add_argument("--json", action="store_true", help="print the counts as one JSON object")
    ap.add_argument("--scan", action="store_true",
                    help="run the compile commands with -M instead of reading Ninja's deps")
    ap.add_argument("--list", choices=sorted(LIBRARIES), help="list the objects reaching one library")
    a = ap.parse_args()
    found = scan_deps(a.build) if a.scan else read_deps(a.build)
    deps = {o: d for o, d in found.items()
            if o.endswith(".o") and not is_test_object(o)}
    reach = {name: sorted(o for o, d in deps.items() if any(rx.search(h) for h in d))
             for name, rx in LIBRARIES.items()}
    if a.list:
        print("\n".join(reach[a.list]))
        return 0
    declared = {o for o in declared_objects(a.build) if not is_test_object(o)}
    missing = len(declared - deps.keys())
    counts = {"objects": len(deps), "unbuilt": missing, **{k: len(v) for k, v in reach.items()}}
    if a.json:
        print(json.dumps(counts))
    else:
        print(f"non-test objects with dependency data: {counts['objects']}"
              f" (declared but not built: {missing})")
        for name in LIBRARIES:
            print(f"{name}: {counts[name]}")
    return 1 if missing else 0


if __name__ == "__main__":
    sys.exit(main())
