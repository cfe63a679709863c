#!/usr/bin/env bash
# tools/plot/plot_estimates.py on a short neuro flight: both figure kinds produce real PNG
# images, and missing or malformed CSVs are refused with a message and exit code 2.
# Usage: plot_test.sh WINDHOVER_SIM PLOT_ESTIMATES_PY. Fails without matplotlib: a figure test
# that skips would prove nothing.
set -uo pipefail
sim="$1"
plot="$2"
py=/usr/bin/python3
if ! "$py" -c 'import matplotlib' 2>/dev/null; then
  echo "FAIL: $py has no matplotlib (Debian python3-matplotlib; run tools/setup-deps.sh)"
  exit 1
fi
dir="$(mktemp -d)"
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

# A PNG file starts with its 8-byte signature; an image with axes, lines and text is well
# above 10 kB, an empty canvas of this size far below.
check_png() {
  local f="$1"
  [ -f "$f" ] || { fail "$f not written"; return; }
  [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || fail "$f is not a PNG"
  [ "$(stat -c %s "$f")" -gt 10000 ] || fail "$f is only $(stat -c %s "$f") bytes"
}

"$sim" --estimator neuro --payload step --wind step --duration 5 --csv "$dir/flight.csv" >/dev/null ||
  fail "windhover-sim failed"
"$py" "$plot" mass "$dir/flight.csv" "$dir/mass.png" --title "test: mass" || fail "mass plot failed"
"$py" "$plot" wind "$dir/flight.csv" "$dir/wind.png" || fail "wind plot failed"
check_png "$dir/mass.png"
check_png "$dir/wind.png"

# stats: one JSON object with the means docs/figures.md quotes.
"$py" "$plot" stats "$dir/flight.csv" --from 4.5 >"$dir/stats.json" || fail "stats failed"
"$py" -c 'import json, sys; d = json.load(open(sys.argv[1])); assert d["ticks"] == 50 and d["mass_true_mean_kg"] > 1.5, d' \
  "$dir/stats.json" || fail "stats output: $(cat "$dir/stats.json")"

# expect_refused NAME PATTERN CSV: exit 2, PATTERN on stderr, no image.
expect_refused() {
  local name="$1" pattern="$2" csv="$3"
  "$py" "$plot" mass "$csv" "$dir/$name.png" 2>"$dir/err"
  local code=$?
  [ "$code" -eq 2 ] || fail "$name: exit $code, expected 2"
  grep -qF -- "$pattern" "$dir/err" || fail "$name: stderr lacks '$pattern': $(cat "$dir/err")"
  [ -e "$dir/$name.png" ] && fail "$name: an image was written"
}
expect_refused missing "cannot open" "$dir/nonexistent.csv"
: >"$dir/empty.csv"
expect_refused empty "empty file" "$dir/empty.csv"
printf 'a,b,c\n1,2,3\n4,5,6\n' >"$dir/foreign.csv"
expect_refused foreign "mass_true_kg, mass_est_kg missing" "$dir/foreign.csv"
head -n 50 "$dir/flight.csv" >"$dir/short_row.csv"
echo "0.50,1,2" >>"$dir/short_row.csv"
expect_refused short_row "short_row.csv:51: 3 fields" "$dir/short_row.csv"
sed '10s/^[^,]*,/0.09x,/' "$dir/flight.csv" >"$dir/bad_number.csv"
expect_refused bad_number "bad_number.csv:10: t_s \"0.09x\" is not a number" "$dir/bad_number.csv"
# NaN in line 20's mass_est_kg, found by its header (the value there depends on the estimator's
# defaults: with the rls bootstrap it is no longer the nominal mass).
est_col=$(head -n 1 "$dir/flight.csv" | tr ',' '\n' | grep -nx mass_est_kg | cut -d: -f1)
awk -F, -v OFS=, -v c="$est_col" 'NR == 20 { $c = "nan" } 1' "$dir/flight.csv" >"$dir/nan.csv"
expect_refused nan "nan.csv:20: mass_est_kg \"nan\" is not finite" "$dir/nan.csv"
head -n 2 "$dir/flight.csv" >"$dir/one_row.csv"
expect_refused one_row "1 data rows" "$dir/one_row.csv"

if [ "$failures" -ne 0 ]; then
  echo "$failures check(s) failed" >&2
  exit 1
fi
echo "plot_estimates: all checks passed"
