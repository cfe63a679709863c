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
# Timer mode (docs/timing.md, "Pre-emptible learning"): after "O" the SysTick handler runs the
# control part and the main loop the learning, on its own stack; no plant, so no snapshot and
# nothing to learn: the run checks the mode's start, its counters and a clean close.
out=$( (printf 'O\r'; sleep 1; printf 'C\r') | timeout 30 "$qemu" -M "$board" -display none -monitor none \
      -serial stdio -semihosting-config enable=on,target=native,arg=windhover-fw,arg=estimator=neuro \
      -kernel "$image" 2>&1)
rc=$?
echo "$out"
[ $rc -eq 0 ] || { echo "boot test: timer mode exit code $rc, expected 0"; exit 1; }
line=$(echo "$out" | grep 'closed steps=')
val() { echo "$line" | tr ' ' '\n' | sed -n "s/^$1=//p"; }
ticks=$(val ticks)
[ -n "$ticks" ] && [ "$ticks" -gt 0 ] || { echo "boot test: no timer ticks ($ticks)"; exit 1; }
[ "$(val steps)" = "$ticks" ] || { echo "boot test: steps $(val steps) != ticks $ticks"; exit 1; }
[ "$(val missed_snapshots)" = "$ticks" ] || { echo "boot test: a snapshot without a plant?"; exit 1; }
[ "$(val learning_dropped)" = 0 ] || { echo "boot test: learning dropped without learning work"; exit 1; }
for k in late_commands learning_behind learning_jobs control_max_us learning_stack_used learning_stack_size; do
  [ -n "$(val $k)" ] || { echo "boot test: no $k in the closing report"; exit 1; }
done
[ "$(val learning_stack_used)" -gt 0 ] || { echo "boot test: the learning never ran on its stack"; exit 1; }
echo "boot test: passed"
