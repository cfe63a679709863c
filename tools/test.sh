#!/usr/bin/env bash
# Every test: install what is missing, build the Cortex-M7 image and run its tests (link proof,
# boot), build, run the whole CTest suite (the vcan tests boot
# user-mode Linux once when the kernel has no CAN: tools/uml/run-in-uml.sh), then the math suite
# and the neural-network, estimator and CAN (codec, candump reader) unit suites again under AddressSanitizer and
# UndefinedBehaviorSanitizer.
# Last, the libFuzzer targets (tests/fuzz, docs/fuzzing.md): a clang build of the fuzzers and
# the code they reach, and a bounded, deterministic run of each (CTest label fuzz).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup-deps.sh
jobs="$(nproc)"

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

if [ -f tests/math/CMakeLists.txt ] && grep -q windhover_math_tests tests/math/CMakeLists.txt; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs" --target windhover_math_tests windhover-qformat \
    windhover_nn_tests windhover_estimation_tests windhover_can_tests
  ctest --preset asan -L 'math|unit' -j "$jobs"
fi

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$jobs"
rm -f build-fuzz/tests/fuzz/fuzz-report.txt
ctest --preset fuzz -j "$jobs"
# Executions, rate and coverage of each run.
cat build-fuzz/tests/fuzz/fuzz-report.txt
