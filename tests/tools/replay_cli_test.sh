#!/usr/bin/env bash
# windhover-replay's command line: the malformed-trace corpus (each file: exit 2, an error
# naming file, line 3 and column, the expected status, no crash), a real candump -L / -l log
# (--parse-only counts by kind and interface), a trace cut by a killed writer (reported, the
# complete lines replayed), a changed command (exit 1 at its tick), bad flags (exit 2).
set -uo pipefail
replay="$1"
data="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail=0
bad() { echo "FAIL: $*" >&2; fail=1; }
py() { /usr/bin/python3 -c "$@"; }

# 1. The corpus.
n=0
while read -r file line status; do
  case "$file" in '#'*|'') continue ;; esac
  n=$((n + 1))
  f="$data/malformed/$file"
  for mode in "--parse-only" ""; do
    "$replay" $mode --verbose --json "$f" > "$work/out.json" 2> "$work/err.txt"
    rc=$?
    [ "$rc" -eq 2 ] || bad "$file $mode: exit $rc, expected 2 (over 128 is a crash)"
    grep -q "^$f:$line:[0-9]*: $status: " "$work/err.txt" ||
      bad "$file $mode: stderr lacks '$f:$line:COLUMN: $status: ...': $(head -c 300 "$work/err.txt")"
    py "import json,sys; j=json.load(open('$work/out.json')); e=j['errors'][0]
assert j['match'] is False and e['line']==$line and e['status']=='$status' and e['column']>0, j" ||
      bad "$file $mode: JSON error entry"
  done
done < "$data/malformed/expected.txt"
[ "$n" -ge 20 ] || bad "corpus has only $n files"
echo "corpus: $n malformed files, each exit 2 with file:line:column and status"

# 2. Real can-utils logs: standard, extended, remote, error and FD frames on vcan0 and vcan1.
for log in candump-L.log candump-l.log; do
  "$replay" --parse-only --json "$data/candump/$log" > "$work/p.json" || bad "$log: --parse-only exit $?"
  py "import json; j=json.load(open('$work/p.json'))
exp={'vcan0': dict(standard=3, extended=2, remote=2, error=1, fd=1, total=9),
     'vcan1': dict(standard=1, extended=1, remote=1, error=1, fd=3, total=7)}
assert j['valid'] and j['frames']==16 and j['cut'] is None, j
assert j['by_iface']==exp, j['by_iface']
assert j['by_kind']==dict(standard=4, extended=3, remote=3, error=2, fd=4, total=16), j['by_kind']" ||
    bad "$log: counts"
done
echo "real candump logs: counts by kind and interface as sent"

# 3. A trace cut by a killed writer: in the middle of a line about two thirds through.
golden="$data/golden/nominal.log"
size=$(stat -c %s "$golden")
head -c $((size * 2 / 3)) "$golden" > "$work/cut.log"
tail -c 1 "$work/cut.log" | od -c | grep -q '\\n' && bad "the cut landed on a line end"
"$replay" --json "$work/cut.log" > "$work/cut.json" 2> "$work/cut.err"
rc=$?
[ "$rc" -eq 0 ] || bad "cut trace: exit $rc, expected 0 (the complete lines match): $(cat "$work/cut.err")"
grep -q "cut_short" "$work/cut.err" || bad "cut trace: stderr does not say it was cut"
lines=$(wc -l < "$work/cut.log")
py "import json; j=json.load(open('$work/cut.json'))
assert j['match'] and j['trace']['cut']['line']==$lines + 1 and 150 < j['compared'] < 300, j" || bad "cut trace: JSON"
echo "cut trace: reported at line $((lines + 1)), complete lines replayed"

# 4. One recorded command changed: exit 1, the divergence at its tick.
awk 'BEGIN{n=0} / 0804060A#/{ if (n++==77) { sub(/#../, "#00") } } {print}' "$golden" > "$work/changed.log"
"$replay" --json "$work/changed.log" > "$work/ch.json"
rc=$?
[ "$rc" -eq 1 ] || bad "changed command: exit $rc, expected 1"
py "import json; j=json.load(open('$work/ch.json')); d=j['first_divergence']
assert not j['match'] and d['tick']==77 and d['field'].startswith('cmd[') and 'recorded' in d, j" ||
  bad "changed command: first divergence"
"$replay" "$work/changed.log" > "$work/ch.txt"
grep -q "first divergence: tick 77 " "$work/ch.txt" || bad "changed command: text report"
echo "changed command: exit 1, first divergence at tick 77"

# 5. The plant side for canplayer: the fc's frames out, the header kept; alone it has nothing
# to compare (exit 2).
"$replay" --plant-side "$work/side.log" "$golden" 2> /dev/null || bad "--plant-side: exit $?"
head -n1 "$work/side.log" | grep -q '^# windhover-trace v[0-9][0-9]* ' || bad "--plant-side: header not first"
grep -q ' 0804060A#\| 1801550A#' "$work/side.log" && bad "--plant-side: fc frames left"
[ "$(($(wc -l < "$golden") - $(wc -l < "$work/side.log")))" -eq 303 ] || bad "--plant-side: not 303 lines removed"
"$replay" "$work/side.log" > /dev/null 2>&1; [ $? -eq 2 ] || bad "plant side alone: not exit 2"

# 6. Arguments and bad input: a refused command line exits with CLI11's code, bad input 2, each
# with one clear line on stderr naming what was wrong (never a crash), and prints nothing but the JSON with --json.
"$replay" --help > /dev/null || bad "--help"
: > "$work/empty.log"
printf '# windhover-trace v1 estimator=nominal\n# nothing else\n' > "$work/comments.log"
expect2() {  # expect2 PATTERN ARGS...: exit 2, PATTERN on stderr
  local pattern="$1"; shift
  "$replay" "$@" > "$work/a.out" 2> "$work/a.err"
  local rc=$?
  [ "$rc" -eq 2 ] || bad "$*: exit $rc, expected 2"
  grep -q -- "$pattern" "$work/a.err" || bad "$*: stderr lacks '$pattern': $(head -c 300 "$work/a.err")"
  grep -q "terminate called\|Aborted" "$work/a.err" && bad "$*: crashed"
}
expect_cli() {  # expect_cli CODE PATTERN ARGS...: the command line refused with CLI11's CODE (docs/cli.md)
  local code="$1" pattern="$2"; shift 2
  "$replay" "$@" > "$work/a.out" 2> "$work/a.err"
  local rc=$?
  [ "$rc" -eq "$code" ] || bad "$*: exit $rc, expected $code"
  grep -q -- "$pattern" "$work/a.err" || bad "$*: stderr lacks '$pattern': $(head -c 300 "$work/a.err")"
}
expect_cli 106 "TRACE is required"
expect_cli 109 "not expected: --bogus" --bogus "$golden"
expect_cli 105 "estimator" --estimator magic "$golden"
expect_cli 105 "ticks" --ticks sometimes "$golden"
expect_cli 105 "tolerance" --tolerance -1 "$golden"
expect2 "$work/missing.log: cannot open: No such file" "$work/missing.log"
expect2 "$work/missing.log" --parse-only "$work/missing.log"
expect2 "$work: is a directory" "$work"
expect2 "$work: is a directory" --parse-only "$work"
expect2 "$work: is a directory" --json "$work"
py "import json; j=json.load(open('$work/a.out')); assert j['match'] is False and 'directory' in j['error'], j" ||
  bad "directory --json: no JSON error object"
expect2 "$work/empty.log: empty file" "$work/empty.log"
expect2 "$work/empty.log: empty file" --parse-only "$work/empty.log"
expect2 "no CAN frame in 2 lines" "$work/comments.log"
expect2 "need --target" --image /nonexistent.elf "$golden"
expect2 "no such image" --target cortex-m7 --image "$work/missing.elf" "$golden"
expect2 "--scenario: not supported" --scenario "$data/../../tools/scenarios/paper/1-undisturbed.toml" "$golden"
expect2 "not an ELF file" --target cortex-m7 --image "$golden" "$golden"
expect2 "cannot load weights" --target cortex-m7 --weights "$work/missing.w" "$golden"
"$replay" --trajectory linear "$golden" > /dev/null 2>&1; [ $? -eq 1 ] || bad "a flag overriding the header's trajectory: not exit 1"
"$replay" --to 0.5 --json "$golden" > "$work/w.json" || bad "--to 0.5"
py "import json; j=json.load(open('$work/w.json')); assert j['compared']==51, j['compared']" || bad "--to window"
if [ "$fail" -ne 0 ]; then exit 1; fi
echo "replay_cli: all checks passed"
