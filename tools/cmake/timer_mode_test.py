#!/usr/bin/env python3
"""The flight image's timer mode without a plant (docs/timing.md, "Pre-emptible learning").

    timer_mode_test.py QEMU BOARD IMAGE

After "O" the SysTick handler runs the control part every 10 ms and the main loop the learning
on its own stack. With no plant there is no snapshot and nothing to learn, but every tick still
runs the control part, sends its NodeStatus once a second and hands the learning one job. The
test waits for three NodeStatus frames (ticks 0, 100 and 200: an event, not a time), closes the
link and checks the closing report: ticks counted, one control part per step, no snapshot, no
learning job dropped, the background learning run, both stacks measured.
"""
import subprocess
import sys

qemu, board, image = sys.argv[1:4]
NODE_STATUS = b'T1801550A'  # the NodeStatus frame's SLCAN prefix (node 10, priority 24)
p = subprocess.Popen([qemu, '-M', board, '-display', 'none', '-monitor', 'none', '-serial', 'stdio',
                      '-semihosting-config', 'enable=on,target=native,arg=windhover-fw,arg=estimator=neuro',
                      '-kernel', image], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                     stderr=subprocess.STDOUT)
out = b''
try:
    p.stdin.write(b'O\r')
    p.stdin.flush()
    while out.count(NODE_STATUS) < 3:
        b = p.stdout.read1(4096)
        if not b:
            sys.exit(f'timer mode test: the image ended before three NodeStatus frames: {out!r}')
        out += b
    p.stdin.write(b'C\r')
    p.stdin.flush()
    rest, _ = p.communicate(timeout=60)
    out += rest
except subprocess.TimeoutExpired:
    p.kill()
    sys.exit('timer mode test: no close within 60 s')
text = out.decode(errors='replace')
print(text)
if p.returncode != 0:
    sys.exit(f'timer mode test: exit code {p.returncode}, expected 0')
line = next((l for l in text.splitlines() if 'closed steps=' in l), None)
if line is None:
    sys.exit('timer mode test: no closing report')
c = {k: int(v) for k, v in (f.split('=') for f in line.split('closed ')[1].split())}
for key in ('ticks', 'late_commands', 'learning_behind', 'learning_dropped', 'learning_jobs',
            'control_max_us', 'stack_used', 'learning_stack_used', 'learning_stack_size'):
    if key not in c:
        sys.exit(f'timer mode test: no {key} in the closing report')
errors = []
if c['ticks'] < 201:
    errors.append(f"{c['ticks']} ticks before the third NodeStatus (expected at least 201)")
if c['steps'] != c['ticks']:
    errors.append(f"steps {c['steps']} != ticks {c['ticks']}")
if c['missed_snapshots'] != c['ticks'] or c['snapshots'] != 0:
    errors.append('a snapshot without a plant')
if c['learning_dropped'] != 0:
    errors.append(f"{c['learning_dropped']} learning jobs dropped with nothing to learn")
if c['learning_jobs'] + 2 < c['ticks']:
    errors.append(f"the background learning ran {c['learning_jobs']} of {c['ticks']} jobs")
if c['learning_stack_used'] == 0 or c['learning_stack_used'] >= c['learning_stack_size']:
    errors.append(f"learning stack used {c['learning_stack_used']}")
if errors:
    sys.exit('timer mode test: ' + '; '.join(errors))
print(f"timer mode test: passed ({c['ticks']} ticks, {c['learning_jobs']} learning jobs, "
      f"late {c['late_commands']}, main stack {c['stack_used']} B, learning stack {c['learning_stack_used']} B)")
