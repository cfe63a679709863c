#!/usr/bin/env bash
# The paper's grid on a single-node Slurm cluster started here (Debian's slurm-wlm and munge):
# submitted as a job array of 4 tasks (tools/slurm/campaign-array.sbatch), merged with
# windhover-campaign --merge, and the merged tables compared with a single-machine run of the
# same grid. Every wait is bounded; the daemons this test started are stopped on exit.
#   slurm_campaign_test.sh WINDHOVER-CAMPAIGN SOURCE-DIR
# The flights are 4 s long (--duration 4) to keep the test near a minute; the grid is the
# paper's (5 disturbance cases x 6 trajectories x 5 estimators x 10 seeds).
set -euo pipefail
campaign="$(realpath "$1")"
src="$(realpath "$2")"
tasks=4
grid=(--duration 4)

fail() { echo "FAIL: $*" >&2; exit 1; }
for p in /usr/sbin/slurmctld /usr/sbin/slurmd /usr/sbin/munged /usr/bin/sbatch; do
  [ -x "$p" ] || fail "$p missing: tools/setup-deps.sh installs slurm-wlm and munge"
done
[ "$(id -u)" -eq 0 ] || fail "needs root (slurmd runs jobs as their user, munged as munge)"

scratch="$(mktemp -d /tmp/windhover-slurm.XXXXXX)"
started_munge=""
daemon_pids=()
cleanup() {
  local rc=$?
  if [ -f "$scratch/slurm.conf" ]; then
    SLURM_CONF="$scratch/slurm.conf" timeout 10 scontrol shutdown >/dev/null 2>&1 || true
    # The daemons remove their pid files as they stop: a missing file is a stopped daemon.
    for pid in "${daemon_pids[@]}"; do
      for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill "$pid" 2>/dev/null || true
    done
  fi
  if [ -n "$started_munge" ] && [ -f /run/munge/munged.pid ]; then
    kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true
  fi
  if [ $rc -eq 0 ]; then rm -rf "$scratch"; else echo "scratch kept: $scratch" >&2; fi
  exit $rc
}
trap cleanup EXIT

# munge: its run directory lives on a tmpfs; start it unless one already answers.
mkdir -p /run/munge
chown munge:munge /run/munge
chmod 0755 /run/munge
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  runuser -u munge -- /usr/sbin/munged
  started_munge=1
  for _ in $(seq 1 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge >/dev/null || fail "munge does not answer"

# A one-node cluster in the scratch directory; ports of a running cluster would collide.
for port in 6817 6818; do
  if (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null; then fail "port $port in use (another slurm?)"; fi
done
mkdir -p "$scratch/state" "$scratch/spool" "$scratch/log"
cat >"$scratch/slurm.conf" <<CONF
ClusterName=windhover-ci
SlurmctldHost=localhost
AuthType=auth/munge
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=ci Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$scratch/slurm.conf"
/usr/sbin/slurmctld -f "$SLURM_CONF"
/usr/sbin/slurmd -N localhost -f "$SLURM_CONF"
for pidf in "$scratch/slurmctld.pid" "$scratch/slurmd.pid"; do
  for _ in $(seq 1 50); do [ -s "$pidf" ] && break; sleep 0.1; done
  [ -s "$pidf" ] || fail "$pidf not written: the daemon did not start"
  daemon_pids+=("$(cat "$pidf")")
done
idle=""
for _ in $(seq 1 100); do
  state="$(timeout 5 sinfo -h -N -o '%t' 2>/dev/null || true)"
  if [ "$state" = "idle" ]; then idle=1; break; fi
  sleep 0.2
done
[ -n "$idle" ] || { tail -5 "$scratch/log/slurmctld.log" "$scratch/log/slurmd.log" >&2; fail "node not idle after 20 s (state: ${state:-none})"; }

# The array: one slice of the paper's grid per task.
out="$scratch/out"
mkdir -p "$out"
start=$(date +%s)
WINDHOVER_CAMPAIGN="$campaign" timeout 600 sbatch --wait --array="1-$tasks" --chdir="$out" \
  --output="$out/task-%a.out" --export=ALL \
  "$src/tools/slurm/campaign-array.sbatch" "$out" "${grid[@]}" >"$scratch/sbatch.out" ||
  { cat "$out"/task-*.out >&2 || true; fail "array job failed or timed out"; }
echo "array of $tasks tasks done in $(( $(date +%s) - start )) s" >&2
for k in $(seq 1 "$tasks"); do
  n=$(find "$out/shard-$k/cases" -name '*.json' | wc -l)
  [ "$n" -gt 0 ] || fail "task $k flew no case"
  echo "task $k: $n cases" >&2
done

merge_dirs=()
for k in $(seq 1 "$tasks"); do merge_dirs+=("$out/shard-$k"); done
"$campaign" "${grid[@]}" --merge "${merge_dirs[@]}" --out "$out/merged" >"$scratch/merged.md"
"$campaign" "${grid[@]}" --out "$scratch/single" >"$scratch/single.md"

total=$(find "$scratch/single/cases" -name '*.json' | wc -l)
sharded=0
for d in "${merge_dirs[@]}"; do sharded=$((sharded + $(find "$d/cases" -name '*.json' | wc -l))); done
[ "$sharded" -eq "$total" ] || fail "shards hold $sharded case files, the single run $total"
cmp "$scratch/merged.md" "$scratch/single.md" || fail "merged tables differ from the single-machine run"
cmp "$out/merged/summary.json" "$scratch/single/summary.json" || fail "summary.json differs"
cmp "$out/merged/summary.csv" "$scratch/single/summary.csv" || fail "summary.csv differs"
grep -q "payload-step, MSE of the tracking error (paper: Table 3)" "$scratch/merged.md" || fail "no Table 3 in the summary"
echo "PASS: $tasks array tasks, $total cases, merged tables identical to the single-machine run" >&2
