#!/usr/bin/env python3
"""How fast QEMU's emulated UART carries bytes into the flight image (docs/timing.md,
"Real-time PIL"): starts the image as windhover-pil does (mps2-an500, UART0 on a Unix socket),
sends bursts of N bytes of ignored SLCAN commands ("S6\\r") each ended by a lockstep poll, and
prints the median time of five round trips per burst size and the time per byte.
usage: tools/scripts/pil/uart_rate.py IMAGE.elf [extra QEMU arguments]"""
import socket, subprocess, sys, tempfile, time
d = tempfile.mkdtemp(prefix='rtpil-uart')
sock = d + '/uart'
if len(sys.argv) < 2:
    sys.exit(__doc__.splitlines()[-1])
extra = sys.argv[2:]
q = subprocess.Popen(['qemu-system-arm', '-M', 'mps2-an500', '-display', 'none', '-monitor', 'none',
    '-serial', f'unix:{sock},server=on,wait=on', '-semihosting-config', 'enable=on,target=native,arg=windhover-fw',
    '-kernel', sys.argv[1], *extra], stdout=open(d + '/log', 'w'), stderr=subprocess.STDOUT)
for _ in range(200):
    try:
        s = socket.socket(socket.AF_UNIX); s.connect(sock); break
    except OSError:
        time.sleep(0.02)
def roundtrip(payload):
    t = time.perf_counter(); s.sendall(payload + b'A\r'); buf = b''
    while not buf.endswith(b'A\r'): buf += s.recv(4096)
    return time.perf_counter() - t
roundtrip(b'')
for n in (0, 100, 300, 1000, 3000):
    ts = [roundtrip(b'S6\r' * (n // 3)) for _ in range(5)]
    print(n, 'bytes: median %.2f ms' % (sorted(ts)[2] * 1e3), 'per byte %.1f us' % ((sorted(ts)[2]) / max(n, 1) * 1e6))
s.sendall(b'C\r'); q.wait(10)
