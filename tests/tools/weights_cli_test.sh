#!/usr/bin/env bash
# The command-line contracts of windhover-train and of windhover-sim --weights / --save-weights:
# exit codes, messages, and that a bad weights file means no flight (no CSV written).
# Usage: weights_cli_test.sh WINDHOVER_SIM WINDHOVER_TRAIN
set -uo pipefail
sim="$1"
train="$2"
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
failures=0

fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# expect CODE PATTERN CMD...: CMD exits with CODE and its stderr contains PATTERN.
expect() {
  local code="$1" pattern="$2"
  shift 2
  "$@" >"$dir/out" 2>"$dir/err"
  local got=$?
  [ "$got" -eq "$code" ] || fail "exit $got, expected $code: $*  (stderr: $(head -c 300 "$dir/err"))"
  grep -qF -- "$pattern" "$dir/err" || fail "stderr lacks '$pattern': $*  (stderr: $(head -c 300 "$dir/err"))"
}

# --- windhover-train ---
"$train" --help >"$dir/out" 2>&1 || fail "windhover-train --help exited non-zero"
grep -q -- "--epochs" "$dir/out" || fail "windhover-train --help does not list --epochs"
expect 2 "/nonexistent.csv: cannot open" "$train" -o "$dir/w.json" /nonexistent.csv
printf 'not,a,flight\n1,2,3\n' >"$dir/bad.csv"
expect 2 "bad.csv:1: column t_s missing" "$train" -o "$dir/w.json" "$dir/bad.csv"
[ -e "$dir/w.json" ] && fail "windhover-train wrote a weights file for a bad CSV"

# A recorded 3 s neuro flight trains all three networks.
"$sim" --estimator neuro --wind step --duration 3 --csv "$dir/rec.csv" >/dev/null || fail "recording flight failed"
"$train" -o "$dir/w.json" --epochs 30 --json "$dir/rec.csv" >"$dir/train.json" 2>"$dir/err" ||
  fail "windhover-train failed: $(cat "$dir/err")"
for key in '"periods":300' '"mass":{' '"dist_x":{' '"dist_y":{' '"samples":' '"dropped":' '"sse_final":'; do
  grep -qF "$key" "$dir/train.json" || fail "windhover-train --json lacks $key: $(cat "$dir/train.json")"
done
[ "$(wc -l <"$dir/train.json")" -eq 1 ] || fail "windhover-train --json printed more than one line"

# A time window keeps the periods that start and end inside it.
"$train" -o "$dir/w1.json" --epochs 5 --from 1 --to 2 --json "$dir/rec.csv" >"$dir/win.json" 2>"$dir/err" ||
  fail "windhover-train --from/--to failed: $(cat "$dir/err")"
grep -qF '"periods":100' "$dir/win.json" || fail "--from 1 --to 2 did not give 100 periods: $(cat "$dir/win.json")"

# Too short a recording: fewer valid samples than the estimators' minimum.
head -n 6 "$dir/rec.csv" >"$dir/short.csv"
expect 2 "at least 20 are needed" "$train" -o "$dir/short.json" "$dir/short.csv"

# --- windhover-sim --weights ---
"$sim" --estimator neuro --duration 1 --weights "$dir/w.json" --json >"$dir/warm.json" ||
  fail "windhover-sim --weights failed"
grep -q '"mse_t"' "$dir/warm.json" || fail "windhover-sim --weights gave no metrics"

printf '{"format": "windhover-estimator-weights", "format_version": 9}' >"$dir/v9.json"
expect 2 "format_version is 9, this build needs 1" \
  "$sim" --estimator neuro --weights "$dir/v9.json" --csv "$dir/nofly.csv"
[ -e "$dir/nofly.csv" ] && fail "windhover-sim flew (wrote --csv) with a bad weights file"
expect 2 "w.missing: cannot open" "$sim" --estimator neuro --weights "$dir/w.missing"
expect 2 "need --estimator neuro" "$sim" --estimator nominal --weights "$dir/w.json"
expect 2 "need --estimator neuro" "$sim" --estimator oracle --save-weights "$dir/s.json"

# --- windhover-sim --save-weights ---
expect 2 "network is not trained at the end of the flight" \
  "$sim" --estimator neuro --duration 1 --save-weights "$dir/s.json"
[ -e "$dir/s.json" ] && fail "--save-weights wrote untrained networks"
# (the period schedule trains the three networks by 4.6 s, docs/timing.md "Readiness")
"$sim" --estimator neuro --duration 6 --save-weights "$dir/s.json" >/dev/null || fail "--save-weights failed"
grep -qF '"tool": "windhover-sim"' "$dir/s.json" || fail "--save-weights file lacks its provenance"
"$sim" --estimator neuro --duration 1 --weights "$dir/s.json" >/dev/null || fail "--weights of a --save-weights file failed"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "weights CLI: all checks passed"
