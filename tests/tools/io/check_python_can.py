#!/usr/bin/env python3
"""Cross-checks the project's candump writer and reader against python-can (an independent
implementation of the format). Missing python-can is a failure (python_can.py), not a skip.

Known python-can 4.1 limitations, checked as such rather than hidden: its reader recognises an
error frame only when CAN_ERR_BUSERROR (0x80) is set and then drops ID and data; its writer
drops the length of remote frames and writes every error frame as 20000080#.
"""
import subprocess
import sys

import python_can

can = python_can.require()

tool = sys.argv[1]
ours, expected_path, theirs = "interop_ours.log", "interop_expected.txt", "interop_theirs.log"
subprocess.run([tool, "write", ours, expected_path], check=True)
expected = [line.split() for line in open(expected_path)]
failures = []

# 1. python-can reads what we wrote.
msgs = list(can.CanutilsLogReader(ours))
if len(msgs) != len(expected):
    failures.append(f"python-can read {len(msgs)} messages, expected {len(expected)}")
for m, e in zip(msgs, expected):
    t_us, can_id, ext, rtr, err, dlc = (int(x) for x in e[:6])
    data = e[6] if len(e) > 6 else ""
    if round(m.timestamp * 1e6) != t_us:
        failures.append(f"timestamp {m.timestamp!r} != {t_us} us")
    if err:
        if not m.is_error_frame:
            failures.append(f"error frame {e} not seen as error by python-can")
        continue
    got = (m.arbitration_id, int(m.is_extended_id), int(m.is_remote_frame), m.dlc,
           "" if m.is_remote_frame else m.data.hex().upper())
    if got != (can_id, ext, rtr, dlc, data):
        failures.append(f"python-can read {got}, wrote {e}")

# 2. We read what python-can wrote (it appends ' R' to every line).
with can.CanutilsLogWriter(theirs, channel="vcan0") as w:
    for m in msgs:
        w.on_message_received(m)
out = subprocess.run([tool, "read", theirs], check=True, capture_output=True, text=True).stdout
back = [line.split() for line in out.splitlines()]
if len(back) != len(expected):
    failures.append(f"read back {len(back)} records from python-can's log, expected {len(expected)}")
for b, e in zip(back, expected):
    if e[4] == "1":  # error frame: python-can rewrites it as bus-error class 0x80, no data
        if b[4] != "1" or b[1] != "128":
            failures.append(f"error frame read back as {b}")
        continue
    if e[3] == "1":  # remote: python-can drops the length
        if b[:5] != e[:5]:
            failures.append(f"remote frame read back as {b}, wrote {e}")
        continue
    if b != e:
        failures.append(f"read back {b}, wrote {e}")

for f in failures:
    print("FAIL:", f)
print(f"{len(expected)} frames, {len(failures)} failures")
sys.exit(1 if failures else 0)
