#!/usr/bin/env python3
"""Issue 23's bound for learning under frame loss (CTest frame_loss_learning).

For every trajectory windhover-sim flies, payload step, neuro: once without faults and once
with 10 % of the sensor frames dropped over the whole flight (--fault drop:0.1@0-15, seed 1).
Under loss all three networks must finish their offline training (the JSON's trained key)
and MSE_T must be at most twice the loss-free flight's. 12 flights, about a second in all.
Usage: frame_loss_learning.py build/bin/windhover-sim
"""
import json
import re
import subprocess
import sys

sim = sys.argv[1]
help_text = subprocess.run([sim, "--help"], check=True, capture_output=True, text=True).stdout
m = re.search(r"--trajectory TEXT:\{([^}]*)\}", help_text)
if not m:
    sys.exit("frame_loss_learning: cannot read the trajectories from %s --help" % sim)
trajectories = m.group(1).split(",")


def fly(traj, faults):
    cmd = [sim, "--trajectory", traj, "--payload", "step", "--estimator", "neuro", "--seed", "1", "--json"] + faults
    return json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=120).stdout)


failures = []
print("| trajectory | MSE_T loss-free | MSE_T drop 10 % | ratio | networks trained |")
for traj in trajectories:
    free = fly(traj, [])
    lossy = fly(traj, ["--fault", "drop:0.1@0-15"])
    if lossy["fault_counters"]["dropped"] == 0:
        failures.append("%s: the fault dropped no frame" % traj)
    nets = lossy["estimators"]
    trained = [n for n in ("mass", "dist_x", "dist_y") if nets[n].get("trained") and nets[n]["offline_trainings"] >= 1]
    ratio = lossy["mse_t"] / free["mse_t"]
    print("| %s | %.4f | %.4f | %.3f | %s |" % (traj, free["mse_t"], lossy["mse_t"], ratio, ", ".join(trained)))
    for n in ("mass", "dist_x", "dist_y"):
        if n not in trained:
            failures.append("%s: the %s network never trained (%s)" % (traj, n, nets[n].get("reason", "no trained key")))
    if ratio > 2.0:
        failures.append("%s: MSE_T %.4f under loss, more than twice %.4f" % (traj, lossy["mse_t"], free["mse_t"]))
if len(trajectories) < 6:
    failures.append("only %d trajectories in --help" % len(trajectories))
for f in failures:
    print("FAIL " + f)
sys.exit(1 if failures else 0)
