#!/usr/bin/env bash
# The UML runner itself: the command sees an up vcan0, and its exit status comes back through
# user-mode Linux (whose own exit status does not carry it).
set -euo pipefail
runner="$1"
set +e
"$runner" sh -c 'ip -d link show vcan0 | grep -q "vcan" && [ -w /tmp ] && exit 7'
rc=$?
set -e
if [ "$rc" -ne 7 ]; then
  echo "FAIL: expected exit status 7 from inside, got $rc" >&2
  exit 1
fi
echo "runner: vcan0 up inside, exit status 7 propagated"
