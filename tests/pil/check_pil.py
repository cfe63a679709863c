#!/usr/bin/env python3
"""Flies windhover-pil --compare-sitl --json with the given flags; fails unless the image flew
every tick (no missed snapshot but tick 0's under a sensor profile, no ESC timeout), closed cleanly, and every metric is within 1 %
of windhover-sim's. Prints the comparison (first differing tick, LSB) and the wall time."""
import json
import subprocess
import sys

pil, flags = sys.argv[1], sys.argv[2:]
# Under a sensor profile the first tick has no IMU interval yet (docs/estimator.md): one
# missed snapshot is the flight's own; any other is a failure.
allowed_missed = 1 if any(f in ('mocap', 'gnss') for f in flags) else 0
proc = subprocess.run([pil, '--compare-sitl', '--json', *flags], capture_output=True, text=True)
sys.stderr.write(proc.stderr)
if proc.returncode != 0:
    sys.exit(f'windhover-pil failed with exit code {proc.returncode}')
lines = [l for l in proc.stdout.splitlines() if l.strip()]
if len(lines) != 1:
    sys.exit(f'expected one JSON line on stdout, got {len(lines)}')
j = json.loads(lines[0])
cmp = j['pil']['compare_sitl']
print(json.dumps({'wall_time_s': j['pil']['wall_time_s'], 'compare_sitl': cmp}, indent=1))
problems = []
if j['counters']['missed_snapshots'] != allowed_missed:
    problems.append('missed snapshots')
if j['counters']['esc_timeouts'] != 0:
    problems.append('ESC timeouts')
if cmp['commands_missing'] != 0:
    problems.append(f"{cmp['commands_missing']} rotor commands missing")
for key, rel in cmp['relative_difference'].items():
    if abs(rel) > 0.01:
        problems.append(f'{key} differs by {rel * 100:.3f} % from windhover-sim')
if problems:
    sys.exit('PIL flight does not match SITL: ' + '; '.join(problems))
