#!/usr/bin/env bash
# How the estimators' cost grows (docs/timing.md, "Growth"): runs the Google Benchmark
# micro-benchmarks (tests/bench/bench_growth.cpp) and writes their medians as a Markdown table
# on stdout and a plot of host time against hidden size, window and data-set size.
#   tools/scripts/wcet/growth.sh [OUT_PNG] [REPETITIONS]    (default docs/figures/timing_growth.png, 5)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
png="${1:-$root/docs/figures/timing_growth.png}"
reps="${2:-5}"
bench="$root/build/bin/windhover_growth_bench"
[ -x "$bench" ] || { echo "growth.sh: $bench missing (cmake --build --preset default --target windhover_growth_bench)" >&2; exit 2; }
json="$(mktemp)"
trap 'rm -f "$json"' EXIT
"$bench" --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true \
  --benchmark_format=json >"$json" 2>/dev/null
/usr/bin/python3 - "$json" "$png" <<'PY'
import json, re, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
j = json.load(open(sys.argv[1]))
med = {}
for b in j["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    us = b["real_time"] * {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]]
    med[b["run_name"]] = us
def get(name):
    return med.get(name, float("nan"))
print(f"load average at the run: {j['context'].get('load_avg', ['?'])}")
print()
print("| kernel [µs, median] | 10 hidden | 20 hidden | 40 hidden |")
print("|---|---:|---:|---:|")
rows = [("MLP forward", "BM_Forward<{h}>"), ("Jacobian row", "BM_JacobianRow<{h}>"),
        ("online iteration, window 8, 1 trial (N x N)", "BM_OnlineIteration<{h}, 8>/1"),
        ("online iteration, window 8, 4 trials (N x N)", "BM_OnlineIteration<{h}, 8>/4"),
        ("offline epoch, 200 samples (P x P)", "BM_OfflineEpoch<{h}, 200>")]
for label, pat in rows:
    print(f"| {label} | " + " | ".join(f"{get(pat.format(h=h)):.3f}" for h in (10, 20, 40)) + " |")
print()
print("| 20 hidden [µs, median] | 4 | 8 | 16 |")
print("|---|---:|---:|---:|")
for t in (1, 4):
    print(f"| online iteration vs window, {t} trial(s) | " + " | ".join(f"{get(f'BM_OnlineIteration<20, {n}>/{t}'):.3f}" for n in (4, 8, 16)) + " |")
print()
print("| 20 hidden [µs, median] | 100 samples | 200 | 400 |")
print("|---|---:|---:|---:|")
print("| offline epoch vs data set | " + " | ".join(f"{get(f'BM_OfflineEpoch<20, {d}>'):.1f}" for d in (100, 200, 400)) + " |")
fig, ax = plt.subplots(1, 3, figsize=(12, 3.6))
H = [10, 20, 40]
for label, pat in rows:
    ax[0].plot(H, [get(pat.format(h=h)) for h in H], marker="o", label=label)
ax[0].set_xlabel("hidden units"); ax[0].set_ylabel("host time [µs]"); ax[0].set_yscale("log"); ax[0].set_xscale("log", base=2)
ax[0].legend(fontsize=6)
W = [4, 8, 16]
for t in (1, 4):
    ax[1].plot(W, [get(f"BM_OnlineIteration<20, {n}>/{t}") for n in W], marker="o", label=f"{t} trial(s)")
ax[1].set_xlabel("online window [samples]"); ax[1].set_ylabel("host time [µs]"); ax[1].set_xscale("log", base=2); ax[1].legend(fontsize=7)
D = [100, 200, 400]
ax[2].plot(D, [get(f"BM_OfflineEpoch<20, {d}>") for d in D], marker="o", label="offline epoch")
ax[2].set_xlabel("offline data set [samples]"); ax[2].set_ylabel("host time [µs]"); ax[2].set_xscale("log", base=2); ax[2].legend(fontsize=7)
fig.suptitle("windhover estimators: host time against size (tests/bench/bench_growth.cpp)", fontsize=9)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=110)
PY
echo "plot: $png" >&2
