#!/usr/bin/env bash
# Every test: install what is missing, build the Cortex-M7 image and run its tests (link proof,
# boot), build, run the whole CTest suite (the vcan tests boot
# user-mode Linux once when the kernel has no CAN: tools/uml/run-in-uml.sh).
# Then the sanitizer stage: the whole project built again with the asan preset (Debug, so
# assertions stay on, at -O1, AddressSanitizer + UndefinedBehaviorSanitizer; no benchmarks), and
# every test of the labels unit, math, functional, alloc, tools (the program command lines, bad
# input, killed flights, golden replays, plots), golden, interop (python-can, DBC) and docs run
# under it. The asan test preset (CMakePresets.json) leaves out, by label:
#   vcan, e2e    the user-mode Linux suite: its real-time flight measures lateness, which the
#                sanitizers' slowdown would swamp, and the same programs' code runs under the
#                sanitizers in the functional two-process tests (tests/canproc, tests/vcan's
#                command-line tests);
#   pil, image, wcet  the Cortex-M7 image in QEMU: the image is built by arm-none-eabi-g++
#                without sanitizers, and wcet measures time;
#   slurm        the campaign as a Slurm job array: it tests the cluster plumbing, and the
#                campaign itself runs under the sanitizers in tools_campaign_cli.
# windhover_alloc_tests (label alloc) is not built in sanitizer builds at all: its counting
# allocator replaces malloc, which the sanitizers own (tests/alloc/CMakeLists.txt); the Eigen
# no-malloc guard of the same label runs. No test at all is an error (--no-tests=error).
# WINDHOVER_ASAN=quick (for a developer's run, not CI's): only the math, neural-network,
# estimator and CAN unit suites under the sanitizers. docs/sanitizers.md has the stage's times.
# Last, the libFuzzer targets (tests/fuzz, docs/fuzzing.md): a clang build of the fuzzers and
# the code they reach, and a bounded, deterministic run of each (CTest label fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-deps.sh
jobs="$(nproc)"
case "${WINDHOVER_ASAN:-full}" in
  full | quick) ;;
  *) echo "tools/test.sh: WINDHOVER_ASAN='${WINDHOVER_ASAN}' is neither full nor quick" >&2; exit 2 ;;
esac

# The Cortex-M7 image first: its link proof and boot test, and the host suite's PIL flight
# (tests/pil) flies it.
cmake --preset cortex-m7 >/dev/null
cmake --build --preset cortex-m7 -j "$jobs"
ctest --preset cortex-m7

cmake --preset default >/dev/null
cmake --build --preset default -j "$jobs"
rm -f build/tests/vcan/vcan-report.txt
ctest --preset default -j "$jobs"
# CTest hides a passing test's output: show what the vcan tests measured (real-time lateness,
# ESC stop after the fc was killed, benchmark).
if [ -f build/tests/vcan/vcan-report.txt ]; then cat build/tests/vcan/vcan-report.txt; fi

cmake --preset asan >/dev/null
asan_start=$SECONDS
if [ "${WINDHOVER_ASAN:-full}" = quick ]; then
  cmake --build --preset asan -j "$jobs" --target windhover_math_tests windhover-qformat \
    windhover_nn_tests windhover_estimation_tests windhover_can_tests
  asan_built=$SECONDS
  ctest --preset asan --no-tests=error -L 'math|unit' -j "$jobs"
else
  cmake --build --preset asan -j "$jobs"
  asan_built=$SECONDS
  ctest --preset asan --no-tests=error -j "$jobs"
fi
echo "asan stage: build $((asan_built - asan_start)) s, tests $((SECONDS - asan_built)) s"

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs"
rm -f build-fuzz/tests/fuzz/fuzz-report.txt
ctest --preset fuzz -j "$jobs"
# Executions, rate and coverage of each run.
cat build-fuzz/tests/fuzz/fuzz-report.txt
