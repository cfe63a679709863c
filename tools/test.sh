#!/usr/bin/env bash
# Every test, at one of two depths (README, "The two commands"):
#
#   tools/test.sh          the contributor's depth: install what is missing; build the Cortex-M7
#                          image and run its tests (link proof, boot); build the host tree and
#                          run the whole CTest suite (the vcan tests boot user-mode Linux once
#                          when the kernel has no CAN: tools/uml/run-in-uml.sh); the firmware's
#                          math, network, estimator and CAN unit suites and the Eigen no-malloc
#                          guard under AddressSanitizer + UndefinedBehaviorSanitizer (target and
#                          label asan_quick, tests/CMakeLists.txt); a smoke run of every
#                          libFuzzer target (label fuzz_smoke: a twentieth of CI's inputs).
#   tools/test.sh --full   CI's depth (.ci/run): the same, but the whole project under the
#                          sanitizers (every test of the asan test preset, which holds those
#                          suites) and the full bounded fuzz runs (label fuzz) instead.
#
# The asan test preset (CMakePresets.json) leaves out, by label, what a sanitizer build does not
# define either (tests/CMakeLists.txt):
#   vcan, e2e    the user-mode Linux suite: its real-time flight measures lateness, which the
#                sanitizers' slowdown would swamp, and the same programs' code runs under the
#                sanitizers in the functional two-process tests (tests/tools/canproc, tests/vcan's
#                command-line tests);
#   pil, image, wcet  the Cortex-M7 image in QEMU: the image is built by arm-none-eabi-g++
#                without sanitizers, and wcet measures time;
#   slurm        the campaign as a Slurm job array: it tests the cluster plumbing, and the
#                campaign itself runs under the sanitizers in tools_campaign_cli.
# windhover_alloc_tests (label alloc) is built only outside the sanitizers: its counting allocator
# replaces malloc, which the sanitizers own; the Eigen no-malloc guard (also alloc) is built only
# in the sanitizer tree, where every object has Eigen's guard and assertions on
# (tests/alloc/CMakeLists.txt). No test at all is an error (noTestsAction in every test preset).
# WINDHOVER_ASAN, the older switch, still works: quick is the contributor's depth, full is --full.
# The end prints each stage's time in seconds. docs/sanitizers.md, docs/fuzzing.md: the stages.
set -euo pipefail
cd "$(dirname "$0")/.."

usage="usage: tools/test.sh [--full]"
full=0
for arg in "$@"; do
  case "$arg" in
    --full) full=1 ;;
    -h | --help) echo "$usage"; exit 0 ;;
    *) echo "tools/test.sh: unknown argument '$arg' ($usage)" >&2; exit 2 ;;
  esac
done
case "${WINDHOVER_ASAN-}" in
  "") ;;
  quick)
    if [ "$full" = 1 ]; then
      echo "tools/test.sh: WINDHOVER_ASAN=quick contradicts --full; unset it" >&2; exit 2
    fi ;;
  full) full=1 ;;
  *) echo "tools/test.sh: WINDHOVER_ASAN='${WINDHOVER_ASAN}' is neither full nor quick (the depth is now tools/test.sh [--full])" >&2; exit 2 ;;
esac
jobs="$(nproc)"

# stage NAME COMMAND...: runs COMMAND and records its wall time; the table is printed at the end,
# also when a stage fails (then the failed stage is the last row).
stage_names=()
stage_secs=()
print_times() {
  local status=$? i
  [ "${#stage_names[@]}" -gt 0 ] || return "$status"
  echo "tools/test.sh$([ "$full" = 1 ] && echo ' --full'): stage times [s]"
  for i in "${!stage_names[@]}"; do
    printf '  %-12s %6s\n' "${stage_names[$i]}" "${stage_secs[$i]}"
  done
  printf '  %-12s %6s\n' total "$SECONDS"
  [ "$status" -eq 0 ] || echo "tools/test.sh: stage ${stage_names[-1]} failed (exit $status)"
  return "$status"
}
trap print_times EXIT
stage() {
  local name="$1" start=$SECONDS
  shift
  stage_names+=("$name")
  stage_secs+=("...")
  "$@"
  stage_secs[-1]=$((SECONDS - start))
}

deps() { tools/setup-deps.sh; }

# The Cortex-M7 image first: its link proof and boot test, and the host suite's PIL flight
# (tests/pil) flies it.
cortex_m7() {
  cmake --preset cortex-m7 >/dev/null
  cmake --build --preset cortex-m7 -j "$jobs"
  ctest --preset cortex-m7
}

host() {
  cmake --preset default >/dev/null
  cmake --build --preset default -j "$jobs"
  rm -f build/tests/vcan/vcan-report.txt
  ctest --preset default -j "$jobs"
  # CTest hides a passing test's output: show what the vcan tests measured (real-time lateness,
  # ESC stop after the fc was killed, benchmark).
  if [ -f build/tests/vcan/vcan-report.txt ]; then cat build/tests/vcan/vcan-report.txt; fi
}

# The firmware's unit suites under the sanitizers: windhover_asan_quick builds exactly the
# executables whose tests carry the label asan_quick (tests/CMakeLists.txt), so no stale binary of
# an earlier --full run is tested; and the math docs check of windhover-qformat.
asan_unit() {
  cmake --preset asan >/dev/null
  local start=$SECONDS built
  cmake --build --preset asan -j "$jobs" --target windhover_asan_quick
  built=$SECONDS
  ctest --preset asan -L asan_quick -j "$jobs"
  ctest --preset asan -R '^windhover_qformat_docs$'
  echo "asan stage (asan_quick): build $((built - start)) s, tests $((SECONDS - built)) s"
}

asan_full() {
  cmake --preset asan >/dev/null
  local start=$SECONDS built
  cmake --build --preset asan -j "$jobs"
  built=$SECONDS
  ctest --preset asan -j "$jobs"
  echo "asan stage: build $((built - start)) s, tests $((SECONDS - built)) s"
}

# The libFuzzer targets (tests/fuzz, docs/fuzzing.md): a clang build of the fuzzers and the code
# they reach, then a bounded, deterministic run of each: fuzz-smoke (label fuzz_smoke) or fuzz
# (label fuzz, CI's length). Executions, rate and coverage of each run are shown after.
fuzz() {
  local preset="$1" report="$2"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$jobs"
  rm -f "build-fuzz/tests/fuzz/$report"
  ctest --preset "$preset" -j "$jobs"
  cat "build-fuzz/tests/fuzz/$report"
}

stage deps deps
stage cortex-m7 cortex_m7
stage default host
if [ "$full" = 1 ]; then
  stage asan asan_full
  stage fuzz fuzz fuzz fuzz-report.txt
else
  stage asan-unit asan_unit
  stage fuzz-smoke fuzz fuzz-smoke fuzz-smoke-report.txt
fi
