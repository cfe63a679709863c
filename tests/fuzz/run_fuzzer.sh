#!/usr/bin/env bash
# One bounded libFuzzer run for CTest (tests/fuzz/CMakeLists.txt, docs/fuzzing.md):
#   run_fuzzer.sh FUZZER SEED_CORPUS WORK_DIR REPORT [libFuzzer flags...]
# Starts from an empty WORK_DIR (new inputs go there, the seed corpus in the source tree is only
# read), with a fixed seed so a run repeats; crash inputs are written to WORK_DIR/artifacts/.
# Prints the final executions and coverage and appends one line to REPORT.
set -euo pipefail
fuzzer="$1" seeds="$2" work="$3" report="$4"
shift 4
name="$(basename "$fuzzer")"
rm -rf "$work"
mkdir -p "$work/new" "$work/artifacts"
log="$work/log.txt"
start=$(date +%s.%N)
status=0
"$fuzzer" -seed=1 -timeout=10 -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$@" \
  "$work/new" "$seeds" >"$log" 2>&1 || status=$?
end=$(date +%s.%N)
# The last status line ("#N DONE cov: C ft: F corp: ...") and the final stats.
last="$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)"
execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
cov="$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$last")"
ft="$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$last")"
secs="$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }')"
rate="$(awk -v n="${execs:-0}" -v s="$secs" 'BEGIN { printf "%.0f", (s > 0 ? n / s : 0) }')"
line="$name: ${execs:-?} executions in ${secs} s (${rate}/s), cov ${cov:-?}, ft ${ft:-?}, exit $status"
echo "$line"
echo "$line" >>"$report"
if [ "$status" -ne 0 ]; then
  tail -n 60 "$log"
  echo "crash input(s): $(ls "$work/artifacts")"
fi
exit "$status"
