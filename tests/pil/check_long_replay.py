#!/usr/bin/env python3
"""A long flight recorded by windhover-sim now, replayed open loop through the Cortex-M7 image
in QEMU (windhover-replay --target cortex-m7): every one of its RawCommands must equal the
recording's and the host replay's, bit for bit (the floating-point contract,
docs/floating-point.md).

  check_long_replay.py SIM REPLAY TICKS [windhover-sim flags]
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sim, replay, ticks = sys.argv[1], sys.argv[2], int(sys.argv[3])
flags = sys.argv[4:]
work = tempfile.mkdtemp()
try:
    trace = os.path.join(work, 'flight.log')
    subprocess.run([sim, *flags, '--trace', trace], check=True, stdout=subprocess.DEVNULL)
    proc = subprocess.run([replay, '--target', 'cortex-m7', '--json', trace], capture_output=True, text=True)
finally:
    shutil.rmtree(work, ignore_errors=True)
sys.stderr.write(proc.stderr)
lines = [l for l in proc.stdout.splitlines() if l.strip()]
if len(lines) != 1:
    sys.exit(f'expected one JSON line on stdout, got {len(lines)} (exit {proc.returncode})')
j = json.loads(lines[0])
if 'error' in j:
    sys.exit(f"windhover-replay failed: {j['error']}")
ivh, host = j['image_vs_host'], j['host']
print(f"{' '.join(flags)}: image = recording {j['equal']} of {j['compared']}, image = host replay "
      f"{ivh['equal']} of {ivh['compared']} (largest difference {ivh['max_difference_lsb']} LSB, first "
      f"{ivh['first_divergence']}), host = recording {host['equal']} of {host['compared']}; "
      f"QEMU {j['image']['wall_s']:.0f} s")
problems = []
if proc.returncode != 0:
    problems.append(f'exit {proc.returncode}')
if j['compared'] != ticks or j['recorded_commands'] != ticks:
    problems.append(f"compared {j['compared']} of {j['recorded_commands']} recorded, expected {ticks}")
for what, r in (('image against the recording', j), ('image against the host', ivh), ('host against the recording', host)):
    if r['equal'] != ticks or r['divergent'] != 0:
        problems.append(f"{what}: {r['equal']} of {r['compared']} equal")
c = j['image']['counters']
# Under a sensor profile the first tick has no IMU interval yet (docs/estimator.md): one missed
# snapshot is the flight's own.
allowed_missed = 1 if any(f in ('mocap', 'gnss') for f in flags) else 0
if c.get('steps') != j['ticks'] or c.get('missed_snapshots') != allowed_missed:
    problems.append(f"image counters: {c}")
if problems:
    sys.exit('long replay on the Cortex-M7 image: ' + '; '.join(problems))
