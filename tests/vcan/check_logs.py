#!/usr/bin/env python3
"""Reads candump-format logs with python-can's CanutilsLogReader (an implementation independent
of the project's) and writes one canonical line per frame: timestamp_us id extended remote
error dlc data. Exits 1 when the logs do not hold the same frames, frame for frame.

usage: check_logs.py OUT LOG [LOG...]   (OUT gets the canonical form of the first log)

Missing python-can is a failure, not a skip (tests/tools/io/python_can.py).
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "tools", "io"))
import python_can  # noqa: E402  (tests/tools/io/python_can.py)

can = python_can.require()


def canonical(path):
    lines = []
    for m in can.CanutilsLogReader(path):
        data = "" if m.is_remote_frame else m.data.hex().upper()
        lines.append(f"{round(m.timestamp * 1e6)} {m.arbitration_id} {int(m.is_extended_id)} "
                     f"{int(m.is_remote_frame)} {int(m.is_error_frame)} {m.dlc} {data}".rstrip())
    return lines


out, logs = sys.argv[1], sys.argv[2:]
ref = canonical(logs[0])
failures = 0
for path in logs[1:]:
    other = canonical(path)
    if other != ref:
        failures += 1
        first = next((i for i, (a, b) in enumerate(zip(ref, other)) if a != b), min(len(ref), len(other)))
        print(f"FAIL: {path}: {len(other)} frames against {len(ref)} in {logs[0]}; first difference at "
              f"frame {first}: {other[first] if first < len(other) else '<end>'} vs "
              f"{ref[first] if first < len(ref) else '<end>'}")
with open(out, "w") as f:
    f.write("\n".join(ref) + "\n")
print(f"python-can {can.__version__}: {len(ref)} frames in each of {len(logs)} logs, {failures} disagreeing")
sys.exit(1 if failures else 0)
