#!/usr/bin/env bash
# Flies one scenario as two processes on vcan0: windhover-fc in the background, then
# windhover-plant; both get the same arguments. On a kernel without CAN it runs inside
# user-mode Linux (tools/uml/run-in-uml.sh). Prints the plant's summary on stdout (with --json,
# one JSON object) and the fc's on stderr. Build first (cmake --preset default && cmake --build
# build -j2).
#
#   tools/uml/fly-two-process.sh [--mode lockstep|realtime] [scenario flags] [--weights FILE] [--json]
#
# --weights goes to windhover-fc only; every other flag to both.
#
# In realtime mode both run under SCHED_FIFO (fc 50, plant 60) where that is permitted.
# FC_LOG / PLANT_LOG: candump-format logs of each process's traffic, if set.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="${WINDHOVER_BIN:-$root/build/bin}"
for p in windhover-fc windhover-plant; do
  if [ ! -x "$bin/$p" ]; then
    echo "fly-two-process.sh: $bin/$p not built (cmake --preset default && cmake --build build -j2)" >&2
    exit 2
  fi
done

if [ "${1:-}" != "--inside" ]; then
  exec "$root/tools/uml/run-in-uml.sh" "$0" --inside "$@"
fi
shift

# --weights FILE is the flight controller's alone (the plant has no estimators).
fc_args=()
plant_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --weights)
      [ $# -ge 2 ] || { echo "fly-two-process.sh: --weights needs a FILE" >&2; exit 2; }
      fc_args+=("$1" "$2")
      shift 2
      continue
      ;;
    --weights=*) fc_args+=("$1") ;;
    *) fc_args+=("$1"); plant_args+=("$1") ;;
  esac
  shift
done
set -- "${plant_args[@]}"
if printf '%s\n' "$@" | grep -qxE 'realtime|--mode=realtime'; then
  fc_args+=(--rt-priority 50)
  plant_args+=(--rt-priority 60)
fi
[ -n "${FC_LOG:-}" ] && fc_args+=(--log "$FC_LOG")
[ -n "${PLANT_LOG:-}" ] && plant_args+=(--log "$PLANT_LOG")

tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$bin/windhover-fc" "${fc_args[@]}" --start-timeout 30 > "$tmp/fc.out" 2> "$tmp/fc.err" &
fc_pid=$!
# The plant could start first (it repeats its first snapshot until the fc answers), but in
# lockstep the run is only identical to windhover-sim's trace frame for frame when it need not.
for _ in $(seq 1 3000); do
  grep -q "ready on" "$tmp/fc.err" 2>/dev/null && break
  kill -0 "$fc_pid" 2>/dev/null || break
  sleep 0.01
done
set +e
"$bin/windhover-plant" "${plant_args[@]}"
plant_rc=$?
wait "$fc_pid"
fc_rc=$?
set -e
cat "$tmp/fc.err" >&2
cat "$tmp/fc.out" >&2
if [ "$plant_rc" -ne 0 ]; then exit "$plant_rc"; fi
exit "$fc_rc"
