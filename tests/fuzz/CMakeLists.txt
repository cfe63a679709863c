# libFuzzer targets (docs/fuzzing.md): built only by the `fuzz` preset (clang-14, WINDHOVER_FUZZ),
# which configures nothing else under tests/. Every object of the build carries
# -fsanitize=fuzzer-no-link,address,undefined (CMakePresets.json); the targets link libFuzzer.
#
# CTest runs each target for a bounded, deterministic number of inputs (label fuzz, CI's run,
# `tools/test.sh --full`): a fixed seed, the seed corpus in corpus/<target>/ read-only, the
# inputs it finds in the build tree. tests/fuzz/run_fuzzer.sh prints executions and coverage and
# appends them to fuzz-report.txt, which tools/test.sh shows. A smoke run of each (label
# fuzz_smoke, test preset fuzz-smoke, the contributor's `tools/test.sh`): the same start, a
# twentieth of the inputs (at least the seed corpus once over), its own work directory and
# fuzz-smoke-report.txt.

# windhover_fuzzer(NAME RUNS N MAX_LEN L SOURCES a.cpp LIBS lib ...); NAME.dict beside, if any, is
# its libFuzzer dictionary.
add_custom_target(windhover_fuzzers)
set(WINDHOVER_FUZZ_REPORT ${CMAKE_CURRENT_BINARY_DIR}/fuzz-report.txt)
set(WINDHOVER_FUZZ_SMOKE_REPORT ${CMAKE_CURRENT_BINARY_DIR}/fuzz-smoke-report.txt)
set(WINDHOVER_FUZZ_SMOKE_DIVISOR 20)
function(windhover_fuzzer name)
  cmake_parse_arguments(F "" "RUNS;MAX_LEN" "SOURCES;LIBS" ${ARGN})
  set(dict)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
    set(dict -dict=${CMAKE_CURRENT_SOURCE_DIR}/${name}.dict)
  endif()
  add_executable(fuzz_${name} ${F_SOURCES})
  target_link_libraries(fuzz_${name} PRIVATE ${F_LIBS} windhover_warnings)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(windhover_fuzzers fuzz_${name})
  add_test(NAME fuzz.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/work/${name}
            ${WINDHOVER_FUZZ_REPORT} -runs=${F_RUNS} -max_len=${F_MAX_LEN} ${dict})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
  math(EXPR smoke_runs "${F_RUNS} / ${WINDHOVER_FUZZ_SMOKE_DIVISOR}")
  add_test(NAME fuzz_smoke.${name}
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:fuzz_${name}>
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_BINARY_DIR}/work-smoke/${name}
            ${WINDHOVER_FUZZ_SMOKE_REPORT} -runs=${smoke_runs} -max_len=${F_MAX_LEN} ${dict})
  set_tests_properties(fuzz_smoke.${name} PROPERTIES LABELS fuzz_smoke TIMEOUT 120)
endfunction()

windhover_fuzzer(raw_command RUNS 1000000 MAX_LEN 16
  SOURCES fuzz_raw_command.cpp LIBS windhover_can)
windhover_fuzzer(candump RUNS 50000 MAX_LEN 1024
  SOURCES fuzz_candump.cpp LIBS windhover_candump)
windhover_fuzzer(weights RUNS 25000 MAX_LEN 16384
  SOURCES fuzz_weights.cpp LIBS windhover_weights)
windhover_fuzzer(flight_csv RUNS 100000 MAX_LEN 4096
  SOURCES fuzz_flight_csv.cpp ${PROJECT_SOURCE_DIR}/tools/lib/train/recorded_flight.cpp
  LIBS windhover_input_file)
target_include_directories(fuzz_flight_csv PRIVATE ${PROJECT_SOURCE_DIR})
windhover_fuzzer(scenario_file RUNS 50000 MAX_LEN 4096
  SOURCES fuzz_scenario_file.cpp LIBS windhover_scenario_file)
windhover_fuzzer(flying_cli RUNS 10000 MAX_LEN 512
  SOURCES fuzz_flying_cli.cpp LIBS windhover_cli)
windhover_fuzzer(sensor_frames RUNS 30000 MAX_LEN 1024
  SOURCES fuzz_sensor_frames.cpp LIBS windhover_can)
windhover_fuzzer(dronecan_transfer RUNS 30000 MAX_LEN 1024
  SOURCES fuzz_dronecan_transfer.cpp LIBS windhover_can)
windhover_fuzzer(dronecan_messages RUNS 200000 MAX_LEN 240
  SOURCES fuzz_dronecan_messages.cpp LIBS windhover_can)

# Every program's own command-line parser (tools/*/options.cpp), one target for all of them:
# the first input byte chooses the program (fuzz_tool_cli.cpp, docs/fuzzing.md).
set(_tool_cli_libs windhover_sim_options windhover_pil_options windhover_campaign_options
  windhover_faults_options windhover_train_options windhover_replay_options windhover_wcet_options
  windhover_qformat_options windhover_faultproxy_options)
set(_tool_cli_socketcan 0)
if(TARGET windhover_fc_options AND TARGET windhover_plant_options AND TARGET windhover_canbench_options)
  list(APPEND _tool_cli_libs windhover_fc_options windhover_plant_options windhover_canbench_options)
  set(_tool_cli_socketcan 1)
endif()
windhover_fuzzer(tool_cli RUNS 4000 MAX_LEN 512
  SOURCES fuzz_tool_cli.cpp LIBS ${_tool_cli_libs})
target_compile_definitions(fuzz_tool_cli PRIVATE WINDHOVER_FUZZ_SOCKETCAN=${_tool_cli_socketcan})
