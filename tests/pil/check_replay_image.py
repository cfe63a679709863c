#!/usr/bin/env python3
"""windhover-replay --target cortex-m7 on a recorded trace: the flight image in QEMU must send
every recorded RawCommand bit for bit, and the same as the host replay.

  check_replay_image.py REPLAY TRACE            the trace as recorded: exit 0, all equal
  check_replay_image.py REPLAY TRACE --crowded-tick
                                                tick 5's plant frames repeated 4 times (over the
                                                32 the image's SLCAN receive ring holds): exit 2
                                                with the reason, not a replay with frames lost
  check_replay_image.py REPLAY TRACE --one-lsb  one bit flipped in the lowest bit of cmd[2] of
                                                the RawCommand of tick 123 (one LSB): exit 1,
                                                the one divergence at tick 123, cmd[2], 1 LSB,
                                                and the image still equal to the host
"""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile

replay, trace = sys.argv[1], sys.argv[2]
one_lsb = '--one-lsb' in sys.argv[3:]
TICK, CMD = 123, 2
RAW_COMMAND = ' 0804060A#'  # the flight controller's RawCommand (priority 8, type 1030, node 10)

work = tempfile.mkdtemp()
atexit.register(shutil.rmtree, work, ignore_errors=True)
if '--crowded-tick' in sys.argv[3:]:
    # The plant frames between the RawCommands of ticks 4 and 5 are tick 5's input.
    lines = open(trace).readlines()
    cmds = [i for i, l in enumerate(lines) if RAW_COMMAND in l]
    block = [l for l in lines[cmds[4] + 1:cmds[5]] if RAW_COMMAND not in l and not l.startswith('#')]
    assert len(block) >= 9, block
    crowded = os.path.join(work, 'crowded.log')
    with open(crowded, 'w') as f:
        f.writelines(lines[:cmds[5]] + block * 3 + lines[cmds[5]:])
    proc = subprocess.run([replay, '--target', 'cortex-m7', '--json', crowded], capture_output=True, text=True)
    sys.stderr.write(proc.stderr)
    j = json.loads(proc.stdout)
    print(json.dumps(j))
    if proc.returncode != 2 or 'receive ring holds 32' not in j.get('error', '') or 'tick 5' not in j['error']:
        sys.exit(f'crowded tick: exit {proc.returncode}, {j}')
    sys.exit(0)
if one_lsb:
    # The RawCommands of a trace recorded in process stand one per tick from tick 0 on (the
    # check below confirms the tick). An int14 value of DroneCAN's tail array is its low byte
    # (MSB first) then its high 6 bits, so value j's lowest bit is stream bit 14*j + 7.
    out, n = [], 0
    with open(trace) as f:
        for line in f:
            if RAW_COMMAND in line:
                if n == TICK:
                    head, data = line.rstrip('\n').split('#')
                    b = bytearray.fromhex(data)
                    pos = 14 * CMD + 7
                    b[pos // 8] ^= 0x80 >> (pos % 8)
                    line = head + '#' + b.hex().upper() + '\n'
                n += 1
            out.append(line)
    assert n > TICK + 10, f'{trace}: only {n} RawCommands'
    trace = os.path.join(work, 'one-lsb.log')
    with open(trace, 'w') as f:
        f.writelines(out)

args = [replay, '--target', 'cortex-m7', '--json', trace]
if one_lsb:
    args[1:1] = ['--to', '1.5']  # 151 ticks: enough to show the tick, short in QEMU
proc = subprocess.run(args, capture_output=True, text=True)
sys.stderr.write(proc.stderr)
lines = [l for l in proc.stdout.splitlines() if l.strip()]
if len(lines) != 1:
    sys.exit(f'expected one JSON line on stdout, got {len(lines)} (exit {proc.returncode})')
j = json.loads(lines[0])
if 'error' in j:
    sys.exit(f"windhover-replay failed: {j['error']}")
image, host, ivh = j, j['host'], j['image_vs_host']
print(json.dumps({k: j[k] for k in ('match', 'compared', 'equal', 'divergent', 'max_difference_lsb',
                                     'first_divergence', 'host', 'image_vs_host')}, indent=1))
print(f"image: {j['image']['path']} on {j['image']['board']}, {j['image']['wall_s']:.1f} s wall, "
      f"counters {j['image']['counters']}")
problems = []
expect_rc = 1 if one_lsb else 0
if proc.returncode != expect_rc:
    problems.append(f'exit {proc.returncode}, expected {expect_rc}')
if j['target'] != 'cortex-m7' or j['image']['board'] != 'mps2-an500':
    problems.append('not the Cortex-M7 image')
c = j['image']['counters']
if c.get('steps') != j['ticks'] or c.get('missed_snapshots') != 0 or c.get('slcan_rx_malformed') != 0:
    problems.append(f"image counters: steps {c.get('steps')} for {j['ticks']} ticks, "
                    f"missed {c.get('missed_snapshots')}, malformed {c.get('slcan_rx_malformed')}")
if j['compared'] < 100 or j['compared'] != j['recorded_commands'] or j['replayed_commands'] != j['compared']:
    problems.append(f"compared {j['compared']} of {j['recorded_commands']} recorded, "
                    f"{j['replayed_commands']} replayed")
# The image against the host replay: equal in every case (the change is in the recording).
if not (ivh['match'] and ivh['equal'] == j['compared'] and ivh['max_difference_lsb'] == 0):
    problems.append(f'image and host replay differ: {ivh}')
if one_lsb:
    d = j['first_divergence']
    if not (j['divergent'] == 1 and d and d['tick'] == TICK and d['field'] == f'cmd[{CMD}]'
            and abs(d['replayed']['lsb'] - d['recorded']['lsb']) == 1):
        problems.append(f'one-LSB change not found at tick {TICK} cmd[{CMD}]: {d}')
    if not (host['divergent'] == 1 and host['first_divergence']['tick'] == TICK):
        problems.append(f"host replay: {host}")
else:
    if not (j['match'] and j['equal'] == j['compared'] and j['first_divergence'] is None):
        problems.append('the image does not match the recording')
    if not (host['match'] and host['equal'] == j['compared']):
        problems.append('the host replay does not match the recording')
if problems:
    sys.exit('replay on the Cortex-M7 image: ' + '; '.join(problems))
