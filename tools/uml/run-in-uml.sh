#!/usr/bin/env bash
# Runs one command where the CAN interfaces vcan0 and vcan1 are up, and exits with the
# command's status (vcan1: the plant's side of windhover-faultproxy's two-interface flights).
#
#   tools/uml/run-in-uml.sh [--mem SIZE] [--] CMD [ARG...]
#
# Where the host already has vcan0 (a kernel with CAN), CMD runs directly. Otherwise (a kernel
# without AF_CAN, as on the development and CI machines) it boots user-mode Linux once with
# the host file system as its root, loads can, can-raw, can-dev and vcan, brings up vcan0 and vcan1,
# runs CMD in the current directory with the caller's PATH, HOME and WINDHOVER_*/GTEST_*
# variables, and halts. UML's own exit status does not carry CMD's, so the init script writes
# it to a file on the host file system and this script exits with it.
#
# WINDHOVER_VCAN=auto (default) | host (require the host's vcan0) | uml (always boot UML).
# WINDHOVER_UML_TIMEOUT: seconds before the UML run is killed (default 900).
# WINDHOVER_UML_SCHED: command prefix for host scheduling (default: "chrt -f 10" when
#   permitted, else "nice -n -10" when permitted, else none; set it empty for none).
# Exit codes: CMD's own; 125 when there is neither a usable vcan0 nor a working UML.
set -euo pipefail

mem=512M
while [ $# -gt 0 ]; do
  case "$1" in
    --mem) mem="$2"; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,18p' "$0"; exit 0 ;;
    *) break ;;
  esac
done
if [ $# -eq 0 ]; then
  echo "run-in-uml.sh: no command given (see --help)" >&2
  exit 125
fi

host_has_vcan0() {
  # ARPHRD_CAN = 280; IFF_UP = 0x1.
  [ -r /sys/class/net/vcan0/type ] && [ "$(cat /sys/class/net/vcan0/type)" = 280 ] &&
    [ $(( $(cat /sys/class/net/vcan0/flags) & 1 )) -eq 1 ]
}

mode="${WINDHOVER_VCAN:-auto}"
case "$mode" in
  auto|host|uml) ;;
  *) echo "run-in-uml.sh: WINDHOVER_VCAN must be auto, host or uml, not '$mode'" >&2; exit 125 ;;
esac
if [ "$mode" != uml ] && host_has_vcan0; then
  # vcan1 as well, if it is missing and this user may create it; otherwise the tests that need
  # it say so.
  if [ ! -e /sys/class/net/vcan1 ]; then
    { ip link add dev vcan1 type vcan && ip link set up vcan1; } 2>/dev/null ||
      echo "run-in-uml.sh: the host has vcan0 but no vcan1, and it cannot be created here" >&2
  fi
  exec "$@"
fi
if [ "$mode" = host ]; then
  echo "run-in-uml.sh: WINDHOVER_VCAN=host but the host has no vcan0 that is up" >&2
  exit 125
fi

uml="$(command -v linux.uml || true)"
if [ -z "$uml" ]; then
  echo "run-in-uml.sh: the host has no vcan0 and user-mode Linux is not installed" \
       "(Debian package user-mode-linux); cannot run CAN tests" >&2
  exit 125
fi
modules="/usr/lib/uml/modules/$("$uml" --version 2>/dev/null | tail -n1 | tr -d '[:space:]')"
if [ ! -d "$modules" ]; then
  # --version prints the kernel release; fall back to the one module tree the package ships.
  modules="$(find /usr/lib/uml/modules -mindepth 1 -maxdepth 1 -type d | head -n1)"
fi
if [ -z "$modules" ] || [ ! -d "$modules/kernel" ]; then
  echo "run-in-uml.sh: no UML kernel modules under /usr/lib/uml/modules" >&2
  exit 125
fi

work="$(mktemp -d /tmp/windhover-uml.XXXXXX)"
uml_pid=""
cleanup() {
  if [ -n "$uml_pid" ] && kill -0 "$uml_pid" 2>/dev/null; then kill -9 "$uml_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# The command and the environment, quoted for the shell inside.
printf '%q ' "$@" > "$work/cmd"
{
  for v in PATH HOME LANG LC_ALL TERM TMPDIR; do
    if [ -n "${!v:-}" ]; then printf 'export %s=%q\n' "$v" "${!v}"; fi
  done
  while IFS= read -r v; do printf 'export %s=%q\n' "$v" "${!v}"; done \
    < <(compgen -e | grep -E '^(WINDHOVER_|GTEST_|ASAN_|UBSAN_)' || true)
  printf 'export WINDHOVER_UNDER_UML=1\n'
  printf 'cd %q\n' "$PWD"
} > "$work/env"

cat > "$work/init" <<EOF
#!/bin/sh
# PID 1 inside UML. Everything it reports goes to files on the host file system.
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
fail() { echo "\$1" > "$work/setup-error"; echo 125 > "$work/rc"; halt -f; echo o > /proc/sysrq-trigger; }
mount -t proc proc /proc || fail "mount /proc failed"
mount -t sysfs sysfs /sys || fail "mount /sys failed"
ip link set lo up
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  insmod "$modules/kernel/\$m" || fail "insmod \$m failed"
done
ip link add dev vcan0 type vcan || fail "ip link add vcan0 failed"
ip link set up vcan0 || fail "ip link set up vcan0 failed"
ip link add dev vcan1 type vcan || fail "ip link add vcan1 failed"
ip link set up vcan1 || fail "ip link set up vcan1 failed"
# Lets a logger ask for a large receive buffer (candump -r): a syscall costs tens of
# microseconds in here, and a reader that falls behind a fast lockstep flight loses frames.
echo 16777216 > /proc/sys/net/core/rmem_max
. "$work/env"
/bin/bash -c "\$(cat "$work/cmd")" > "$work/stdout" 2> "$work/stderr" < /dev/null
echo \$? > "$work/rc"
sync
halt -f
echo o > /proc/sysrq-trigger
EOF
chmod +x "$work/init"

start=$(date +%s.%N)
# con0 on fds: UML refuses to start without a console; its messages go to console.log.
# Host scheduling of the UML processes. The real-time tests inside measure lateness, and a
# UML that queues behind other work on the host (a compile on the same two cores) shows host
# stalls of 100 ms, not its own timing. UML runs one guest task at a time, so SCHED_FIFO costs
# the host at most one core while UML computes; when that is not permitted, a raised nice.
sched="${WINDHOVER_UML_SCHED-}"
if [ -z "${WINDHOVER_UML_SCHED+set}" ]; then
  if chrt -f 10 true 2>/dev/null; then sched="chrt -f 10"
  elif [ "$(nice -n -10 nice 2>/dev/null)" = "-10" ]; then sched="nice -n -10"
  fi
fi
$sched timeout --kill-after=10 "${WINDHOVER_UML_TIMEOUT:-900}" \
  "$uml" "mem=$mem" rootfstype=hostfs rootflags=/ rw "init=$work/init" "uml_dir=$work" \
  con=null con0=fd:0,fd:1 < /dev/null > "$work/console.log" 2>&1 &
uml_pid=$!
wait "$uml_pid" || true
uml_pid=""
end=$(date +%s.%N)

# The command's stdout and stderr come back on ours, kept apart (a --json caller parses stdout).
[ -f "$work/stdout" ] && cat "$work/stdout"
[ -f "$work/stderr" ] && cat "$work/stderr" >&2
if [ ! -s "$work/rc" ]; then
  echo "run-in-uml.sh: user-mode Linux ended without reporting an exit code; its console:" >&2
  tail -n 40 "$work/console.log" >&2
  exit 125
fi
if [ -f "$work/setup-error" ]; then
  echo "run-in-uml.sh: setting up vcan0 inside user-mode Linux failed: $(cat "$work/setup-error")" >&2
  tail -n 20 "$work/console.log" >&2
fi
rc="$(cat "$work/rc")"
printf 'run-in-uml.sh: command exited %s inside user-mode Linux (%.1f s including boot; host scheduling: %s)\n' \
  "$rc" "$(awk -v a="$start" -v b="$end" 'BEGIN { print b - a }')" "${sched:-default}" >&2
exit "$rc"
