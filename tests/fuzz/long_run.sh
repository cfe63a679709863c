#!/usr/bin/env bash
# A long libFuzzer run of one target (docs/fuzzing.md), after `cmake --preset fuzz &&
# cmake --build --preset fuzz`:
#   tests/fuzz/long_run.sh TARGET SECONDS [DIR]
# e.g. tests/fuzz/long_run.sh candump 600. Runs build-fuzz/bin/fuzz_TARGET for SECONDS from the
# seed corpus tests/fuzz/corpus/TARGET/ (only read) and the inputs of earlier long runs in DIR
# (default build-fuzz/tests/fuzz/long/TARGET, kept between runs), with the target's dictionary.
# Prints executions, executions per second and coverage; crash inputs go to DIR/artifacts/.
# To keep what it found as seeds: tests/fuzz/long_run.sh --merge TARGET [DIR] adds to the seed
# corpus the fewest inputs that reach every edge DIR and the seeds reach together.
set -euo pipefail
cd "$(dirname "$0")/../.."
merge=0
if [ "${1:-}" = "--merge" ]; then merge=1; shift; fi
target="$1"
fuzzer="$PWD/build-fuzz/bin/fuzz_$target"
seeds="tests/fuzz/corpus/$target"
[ -x "$fuzzer" ] || { echo "long_run.sh: $fuzzer not built (cmake --build --preset fuzz)" >&2; exit 2; }
[ -d "$seeds" ] || { echo "long_run.sh: no seed corpus $seeds" >&2; exit 2; }
dict=()
[ -f "tests/fuzz/$target.dict" ] && dict=(-dict="$PWD/tests/fuzz/$target.dict")
if [ "$merge" -eq 1 ]; then
  dir="$(realpath "${2:-build-fuzz/tests/fuzz/long/$target}")"
  # Coverage here is edges (-use_counters=0): the fewest inputs that reach every edge, not
  # every hit-count bucket, so the seeds stay small.
  "$fuzzer" -merge=1 -use_counters=0 "$(realpath "$seeds")" "$dir/corpus"
  exit 0
fi
seconds="$2"
dir="${3:-build-fuzz/tests/fuzz/long/$target}"
mkdir -p "$dir/corpus" "$dir/artifacts"
# Absolute paths: a harness may change its working directory (fuzz_flying_cli does).
dir="$(realpath "$dir")"
seeds="$(realpath "$seeds")"
max_len="$(sed -n "s/^windhover_fuzzer($target RUNS [0-9]* MAX_LEN \([0-9]*\).*/\1/p" tests/fuzz/CMakeLists.txt)"
"$fuzzer" -seed="${FUZZ_SEED:-0}" -timeout=10 -print_final_stats=1 -max_total_time="$seconds" \
  -max_len="${max_len:-4096}" "${dict[@]}" -artifact_prefix="$dir/artifacts/" \
  "$dir/corpus" "$seeds" 2>&1 | tee "$dir/log.txt" | grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)|^stat::|ERROR|SUMMARY' || true
execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log.txt" | tail -n 1)"
echo "$target: ${execs:-?} executions in $seconds s ($(( ${execs:-0} / seconds ))/s)"
test -z "$(ls -A "$dir/artifacts")" || { echo "findings in $dir/artifacts" >&2; exit 1; }
