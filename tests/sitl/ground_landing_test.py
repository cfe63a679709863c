#!/usr/bin/env python3
"""Issue 22, "Must show": with the ESC link cut from 3 s (windhover-sim --fault esc-link@3-15)
the motors stop at the ESC timeout, the vehicle falls from about 20 m and ends on the ground:
z never below 0 in the CSV, at rest at the end, and the JSON's ground block says when and how
fast it touched down. A flight that never comes near the ground reports no contact.

usage: ground_landing_test.py WINDHOVER_SIM
"""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile


def fly(sim, args, csv_path):
    out = subprocess.run([sim, *args, "--csv", csv_path, "--json"], check=True,
                         capture_output=True, text=True, timeout=120)
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    return json.loads(out.stdout), rows


def main():
    sim = sys.argv[1]
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    with tempfile.TemporaryDirectory() as tmp:
        j, rows = fly(sim, ["--fault", "esc-link@3-15"], os.path.join(tmp, "esc.csv"))
        zs = [float(r["z_m"]) for r in rows]
        check(len(rows) == 1501, f"1501 samples, got {len(rows)}")
        check(min(zs) >= 0.0, f"z never below 0, min {min(zs)}")
        last = rows[-1]
        speed = math.sqrt(sum(float(last[k]) ** 2 for k in ("vx_mps", "vy_mps", "vz_mps")))
        rate = max(abs(float(last[k])) for k in ("p_radps", "q_radps", "r_radps"))
        check(zs[-1] == 0.0, f"ends on the ground, z {zs[-1]}")
        check(speed < 0.05, f"ends at rest, speed {speed} m/s")
        check(rate < 0.05, f"ends without rotation, {rate} rad/s")
        g = j.get("ground")
        check(isinstance(g, dict), "JSON has a ground object")
        g = g or {}
        check(g.get("contact") is True, f"ground.contact true, got {g.get('contact')}")
        check(g.get("landed") is True, f"ground.landed true, got {g.get('landed')}")
        # Motors stop at 3 s + the ESC timeout (0.2 s); a free fall of ~20 m takes ~2 s.
        t0 = g.get("first_contact_s")
        check(isinstance(t0, float) and 4.5 < t0 < 6.0, f"first contact in (4.5, 6) s, got {t0}")
        v0 = g.get("impact_speed_mps")
        check(isinstance(v0, float) and 15.0 < v0 < 25.0, f"impact speed in (15, 25) m/s, got {v0}")
        # The CSV agrees with the JSON: airborne before the contact, on the ground after it.
        if isinstance(t0, float):
            before = [z for r, z in zip(rows, zs) if float(r["t_s"]) < t0 - 0.02]
            after = [z for r, z in zip(rows, zs) if float(r["t_s"]) > t0 + 0.5]
            check(min(before) > 0.0, "airborne before the first contact")
            check(max(after) < 0.01, f"on the ground after it, max z {max(after)}")
        check(j["failsafe"]["level"] == "motor_stop", f"motor_stop, got {j['failsafe']['level']}")

        j, rows = fly(sim, ["--duration", "5"], os.path.join(tmp, "free.csv"))
        g = j.get("ground") or {}
        check(g.get("contact") is False, "an undisturbed flight ends in the air")
        check("first_contact_s" in g and g["first_contact_s"] is None,
              f"first_contact_s null when never touched, got {g.get('first_contact_s', 'missing')}")
        check("impact_speed_mps" in g and g["impact_speed_mps"] is None,
              "impact_speed_mps null when never touched")

    for f in failures:
        print("FAIL:", f)
    if failures:
        return 1
    print("ground landing: ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
