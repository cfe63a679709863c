#!/usr/bin/python3
"""docs/windhover.dbc against the bus, read by a third party (Debian's python3-canmatrix).

Flies windhover-sim with --csv and --trace, decodes every frame of the candump trace with the
DBC and checks: every frame has a DBC message (by ID); every sensor and truth signal equals
the CSV's true value within half its resolution (plus the CSV's own printing error); the
E2E CRC and counter signals are what profile 1 gives; no clipped flag is set; the tick
signal counts samples. Usage: check_dbc_trace.py WINDHOVER_SIM DBC WORKDIR
"""
import csv
import math
import os
import subprocess
import sys

try:
    import canmatrix
    import canmatrix.formats
except ImportError:
    print("FAIL: python3-canmatrix is missing (tools/setup-deps.sh installs it)")
    sys.exit(1)

sim, dbc_path, work = sys.argv[1:4]
os.makedirs(work, exist_ok=True)
csv_path = os.path.join(work, "dbc-flight.csv")
trace_path = os.path.join(work, "dbc-flight.log")
# Payload step and wind step, past the 4 s onset: the truth frames carry non-zero values.
subprocess.run([sim, "--payload", "step", "--wind", "step", "--duration", "6", "--csv", csv_path,
                "--trace", trace_path, "--json"], check=True, stdout=subprocess.DEVNULL)

db = list(canmatrix.formats.loadp(dbc_path).values())[0]
rows = list(csv.DictReader(open(csv_path)))
TS = 0.01


def printed_error(v):
    """Largest error of a value the CSV printed with %.9g."""
    return 0.0 if v == 0 else 0.5 * 10 ** (math.floor(math.log10(abs(v))) - 8)


def col(k, name):
    return float(rows[k][name])


def acc(k, axis):
    # The sensor model's acceleration: the mean over the last period, dv / Ts.
    v1, v0 = col(k, "v%s_mps" % axis), col(k - 1, "v%s_mps" % axis)
    return (v1 - v0) / TS, (printed_error(v1) + printed_error(v0)) / TS


def truth(column):
    return lambda k: (col(k, column), printed_error(col(k, column)))


def plain(column):
    return truth(column)


# Signal -> its true value at sample k (and the CSV's error on it). Acceleration has no
# value at k = 0 (the sensor reports the instantaneous one there): checked from k = 1.
EXPECTED = {
    "pos_x": plain("x_m"), "pos_y": plain("y_m"), "pos_z": plain("z_m"),
    "vel_x": plain("vx_mps"), "vel_y": plain("vy_mps"), "vel_z": plain("vz_mps"),
    "acc_x": lambda k: acc(k, "x"), "acc_y": lambda k: acc(k, "y"), "acc_z": lambda k: acc(k, "z"),
    "roll": plain("roll_rad"), "pitch": plain("pitch_rad"), "yaw": plain("yaw_rad"),
    "rate_p": plain("p_radps"), "rate_q": plain("q_radps"), "rate_r": plain("r_radps"),
    "mass": truth("mass_true_kg"), "dist_x": truth("dist_x_true_mps2"),
    "dist_y": truth("dist_y_true_mps2"), "dist_z": truth("dist_z_true_mps2"),
}


def crc8_j1850(data):
    crc = 0
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


failures = []
checked = {}
counters = {}
tick = None
frames = 0
for line in open(trace_path):
    if not line.startswith("("):
        continue
    ident, data_hex = line.split()[2].split("#")
    can_id = int(ident, 16)
    data = bytes.fromhex(data_hex)
    frames += 1
    frame = db.frame_by_id(canmatrix.ArbitrationId(can_id, extended=len(ident) == 8))
    if frame is None:
        failures.append("no DBC message for ID %s (%s)" % (ident, line.strip()))
        continue
    if not frame.signals:
        continue  # DroneCAN frames: described, not as signals
    sig = {name: d.phys_value for name, d in frame.decode(data).items()}
    # A snapshot is 0x100..0x107 with the sample index in 0x107; the truth pair follows it.
    if can_id == 0x107:
        if tick is not None and int(sig["tick"]) != tick + 1:
            failures.append("tick %d after %d" % (int(sig["tick"]), tick))
        tick = int(sig["tick"])
    k = tick if can_id >= 0x107 else (0 if tick is None else tick + 1)
    want_crc = crc8_j1850([can_id & 0xFF, can_id >> 8] + list(data[1:8]))
    if int(sig["crc"]) != want_crc:
        failures.append("%s k=%d: crc %d, profile 1 gives %d" % (frame.name, k, int(sig["crc"]), want_crc))
    stream = "truth" if can_id >= 0x1F0 else "sensor"
    prev = counters.get((stream, can_id))
    if prev is not None and int(sig["counter"]) != (prev + 1) % 15:
        failures.append("%s k=%d: counter %d after %d" % (frame.name, k, int(sig["counter"]), prev))
    counters[(stream, can_id)] = int(sig["counter"])
    for name, value in sig.items():
        if name.endswith("_clipped"):
            if value != 0:
                failures.append("%s k=%d: %s set" % (frame.name, k, name))
            continue
        if name not in EXPECTED:
            continue
        if name.startswith("acc_") and k == 0:
            continue
        true, csv_err = EXPECTED[name](k)
        step = float(frame.signal_by_name(name).factor)
        if abs(float(value) - true) > 0.5 * step + csv_err + 1e-12:
            failures.append("%s k=%d: %s = %s, true %.9g (resolution %g)" % (frame.name, k, name, value, true, step))
        checked[name] = checked.get(name, 0) + 1

missing = sorted(set(EXPECTED) - set(checked))
if missing:
    failures.append("signals never seen in the trace: %s" % ", ".join(missing))
if tick != len(rows) - 1:
    failures.append("last tick %s, the CSV has %d samples" % (tick, len(rows)))
for f in failures[:20]:
    print("FAIL:", f)
if failures:
    print("%d failures in %d frames" % (len(failures), frames))
    sys.exit(1)
print("ok: %d frames, %d signal values, %d samples: every frame in the DBC, every signal within "
      "half a step of the truth" % (frames, sum(checked.values()), len(rows)))
