#!/usr/bin/env python3
"""The Cortex-M7 image's libm (newlib) against the host's (glibc), bit for bit.

Runs build-cortex-m7/bin/windhover-libm-probe.elf in QEMU on seeded random arguments (uniform
in [-8, 8] and log-uniform magnitudes 1e-6 .. 30, both signs) and counts, per function, the
results that differ from Python's math module (which calls the host's libm), with the largest
difference in ulps and a few examples.
    tools/scripts/wcet/libm_compare.py [N]        (N arguments, default 40000)
"""
import math
import os
import random
import struct
import subprocess
import sys
import tempfile

FUNCS = [("tanh", math.tanh), ("exp", math.exp), ("sin", math.sin), ("cos", math.cos),
         ("asin(tanh)", lambda x: math.asin(math.tanh(x))), ("sqrt(|x|)", lambda x: math.sqrt(abs(x)))]


def ulps(a, b):
    ia = struct.unpack("<q", struct.pack("<d", a))[0]
    ib = struct.unpack("<q", struct.pack("<d", b))[0]
    return abs(ia - ib)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 40000
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
    elf = os.path.join(root, "build-cortex-m7", "bin", "windhover-libm-probe.elf")
    if not os.path.exists(elf):
        sys.exit(f"{elf} missing: cmake --build --preset cortex-m7 --target windhover-libm-probe")
    rng = random.Random(1)
    xs = [rng.uniform(-8, 8) for _ in range(n // 2)]
    xs += [rng.choice((-1, 1)) * 10 ** rng.uniform(-6, math.log10(30)) for _ in range(n - n // 2)]
    with tempfile.TemporaryDirectory() as d:
        with open(os.path.join(d, "args.bin"), "wb") as f:
            f.write(struct.pack(f"<{n}d", *xs))
        r = subprocess.run(["qemu-system-arm", "-M", "mps2-an500", "-nographic", "-monitor", "none",
                            "-serial", "none", "-semihosting-config",
                            "enable=on,target=native,arg=args.bin results.bin", "-kernel", elf],
                           cwd=d, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"the probe exited with {r.returncode}: {r.stdout}{r.stderr}")
        with open(os.path.join(d, "results.bin"), "rb") as f:
            res = struct.unpack(f"<{n * len(FUNCS)}d", f.read())
    print(f"{n} arguments; results of the image's newlib that differ from the host's glibc:")
    for k, (name, fn) in enumerate(FUNCS):
        diff = [(x, res[len(FUNCS) * i + k], fn(x)) for i, x in enumerate(xs)
                if res[len(FUNCS) * i + k] != fn(x)]
        worst = max((ulps(a, b) for _, a, b in diff), default=0)
        ex = "; ".join(f"{name.split('(')[0]}({x!r}) = {a!r} vs {b!r}" for x, a, b in diff[:2])
        print(f"  {name:12s} {len(diff):6d} of {n} ({100.0 * len(diff) / n:.2f} %), at most {worst} ulp"
              + (f"; e.g. {ex}" if ex else ""))


if __name__ == "__main__":
    main()
