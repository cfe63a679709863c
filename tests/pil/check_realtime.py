#!/usr/bin/env python3
"""The real-time PIL run (windhover-pil --realtime --compare-lockstep --json, with the given
flags): the image in timer mode, the plant on the host's clock. Fails unless
  - the image sent no late command: every RawCommand's stamped latency (interrupt to its last
    UART byte, the image's own SysTick counter) is below Ts, and the image's late_commands
    counter, where it reports one, is 0;
  - no tick went without a command and none was stamped twice;
  - at least --min-on-time of the ticks were on time (left in time and reached the plant
    before its boundary: the host's clock, so the bound leaves room for a loaded machine);
  - with --mse-factor F: MSE_T is within a factor F of the lockstep PIL run's (either way).
Prints the real-time figures, the learning counters and the comparison (MSE_T always)."""
import argparse
import json
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument('pil')
ap.add_argument('--min-on-time', type=int, required=True)
ap.add_argument('--mse-factor', type=float)
a, flags = ap.parse_known_args()

proc = subprocess.run([a.pil, '--realtime', '--compare-lockstep', '--json', *flags],
                      capture_output=True, text=True)
sys.stderr.write(proc.stderr)
if proc.returncode != 0:
    sys.exit(f'windhover-pil --realtime failed with exit code {proc.returncode}')
lines = [l for l in proc.stdout.splitlines() if l.strip()]
if len(lines) != 1:
    sys.exit(f'expected one JSON line on stdout, got {len(lines)}')
j = json.loads(lines[0])
rt, learning, cmp = j['pil']['realtime'], j['pil']['learning'], j['pil']['compare_lockstep']
print(json.dumps({'realtime': rt, 'learning': learning, 'image_counters': j['pil']['image_counters'],
                  'mse_t': j['mse_t'], 'lockstep_mse_t': cmp['lockstep']['mse_t'],
                  'mse_t_ratio': cmp['mse_t_ratio'], 'differing_ticks': cmp['differing_ticks'],
                  'first_differing_tick': cmp['first_differing_tick']}, indent=1))
problems = []
if rt['late_commands'] != 0:
    problems.append(f"{rt['late_commands']} late commands (stamped latency >= Ts; worst "
                    f"{rt['command_latency_us']['max']:.0f} us)")
if learning.get('late_commands') not in (None, 0):
    problems.append(f"the image counted {learning['late_commands']} late commands")
if rt['missed_ticks'] != 0:
    problems.append(f"{rt['missed_ticks']} ticks without a command")
if rt['repeated_ticks'] != 0:
    problems.append(f"{rt['repeated_ticks']} ticks stamped twice")
if rt['ticks_on_time'] < a.min_on_time:
    problems.append(f"{rt['ticks_on_time']} of {rt['ticks']} ticks on time, fewer than {a.min_on_time}")
ratio = cmp['mse_t_ratio']
if a.mse_factor is not None and (ratio is None or not (1.0 / a.mse_factor <= ratio <= a.mse_factor)):
    problems.append(f"MSE_T {j['mse_t']:.6f} against lockstep {cmp['lockstep']['mse_t']:.6f} "
                    f"(ratio {ratio}), outside a factor {a.mse_factor}")
if problems:
    sys.exit('real-time PIL run: ' + '; '.join(problems))
