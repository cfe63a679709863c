#!/bin/sh
# The image boots in QEMU, reports its configuration, refuses a bad argument, and closes
# cleanly on the SLCAN close command (no plant attached).
# usage: boot_test.sh QEMU BOARD IMAGE
set -u
qemu=$1 board=$2 image=$3
run() {  # run INPUT ARGS... -> stdout+stderr of QEMU, exit code in $rc
  input=$1; shift
  out=$(printf "$input" | timeout 30 "$qemu" -M "$board" -display none -monitor none -serial stdio \
        -semihosting-config enable=on,target=native,arg=windhover-fw"$*" -kernel "$image" 2>&1)
  rc=$?
}
run 'C\r' ',arg=estimator=neuro,arg=trajectory=linear'
echo "$out"
[ $rc -eq 0 ] || { echo "boot test: exit code $rc, expected 0"; exit 1; }
echo "$out" | grep -q 'ready (.*estimator neuro, trajectory linear)' || { echo "boot test: no ready line"; exit 1; }
echo "$out" | grep -q 'closed steps=0 ' || { echo "boot test: no closing report"; exit 1; }
run 'C\r' ',arg=estimator=psychic'
echo "$out"
[ $rc -eq 2 ] || { echo "boot test: a bad argument gave exit code $rc, expected 2"; exit 1; }
echo "$out" | grep -q "bad value in 'estimator=psychic'" || { echo "boot test: no error message"; exit 1; }
echo "boot test: passed"
