# Tests of the host tools: the shared flying flags, the weights file, the recorded-flight reader and training set
# (windhover-train), the lockstep flight behind windhover-sim --weights, and the plots.
windhover_test(windhover_tools_tests
  SOURCES test_weights_file.cpp test_recorded_flight.cpp test_training_set.cpp test_metrics.cpp
          test_scenario_cli.cpp test_output_file.cpp test_input_file.cpp test_estimator_training.cpp
  LIBS windhover_train windhover_csv_log windhover_campaign windhover_cli windhover_candump
  LABELS tools unit)
# The programs' own command-line parsers (tools/*/options.cpp).
if(TARGET windhover_canbench_options)
  windhover_test(windhover_tool_options_tests
    SOURCES test_tool_options.cpp
    LIBS windhover_sim_options windhover_train_options windhover_replay_options windhover_campaign_options
         windhover_wcet_options windhover_qformat_options windhover_canbench_options
         windhover_faultproxy_options windhover_navlog_options
    LABELS tools unit)
  target_compile_definitions(windhover_tool_options_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
windhover_test(windhover_tools_flight_tests
  SOURCES test_lockstep_flight.cpp test_warm_start.cpp
  LIBS windhover_train windhover_csv_log
  LABELS tools functional)

# The command-line contracts of windhover-train and windhover-sim --weights/--save-weights.
add_test(NAME tools_weights_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/weights_cli_test.sh
          $<TARGET_FILE:windhover-sim> $<TARGET_FILE:windhover-train>
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(tools_weights_cli PROPERTIES LABELS "tools")

# tools/plot: the figures script on a short flight, and its refusal of a malformed CSV.
# Fails when Debian's python3-matplotlib is missing (tools/setup-deps.sh installs it).
add_test(NAME tools_plot_estimates
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh
          $<TARGET_FILE:windhover-sim> ${PROJECT_SOURCE_DIR}/tools/plot/plot_estimates.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(tools_plot_estimates PROPERTIES LABELS "tools")

# Scenario files: the paper's and the examples read back; the corpus of bad files refused with
# file, line and key.
windhover_test(windhover_scenario_file_tests
  SOURCES test_scenario_file.cpp
  LIBS windhover_campaign windhover_scenario_file
  LABELS tools unit)
target_compile_definitions(windhover_scenario_file_tests PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# windhover-campaign: resume after a kill, shards merged, refusals.
add_test(NAME tools_campaign_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_cli_test.sh
          $<TARGET_FILE:windhover-campaign> ${PROJECT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(tools_campaign_cli PROPERTIES LABELS "tools;functional" TIMEOUT 600)

# windhover-replay's library: zero divergence per estimator, one-LSB changes, anomalies, cuts.
windhover_test(windhover_replay_tests
  SOURCES test_replay.cpp
  LIBS windhover_replay
  LABELS tools functional)

# windhover-replay's command line: malformed corpus, real candump logs, cut trace, exit codes.
add_test(NAME replay_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli_test.sh $<TARGET_FILE:windhover-replay>
          ${PROJECT_SOURCE_DIR}/tests/data)
set_tests_properties(replay_cli PROPERTIES LABELS "tools")
# The golden traces (tests/data/golden/regenerate.sh writes them): each replays bit-exactly.
foreach(golden nominal neuro oracle payload-step wind-step)
  add_test(NAME replay_golden_${golden}
    COMMAND $<TARGET_FILE:windhover-replay> ${PROJECT_SOURCE_DIR}/tests/data/golden/${golden}.log)
  set_tests_properties(replay_golden_${golden} PROPERTIES LABELS "tools;golden")
endforeach()

# A flight on real sensors (the trace header's sensors=PROFILE; the flight task on the EKF)
# replays bit-exactly too: recorded now (6 s, neuro), replayed through the current firmware.
foreach(profile mocap gnss)
  add_test(NAME replay_sensors_${profile}
    COMMAND sh -c "\"$1\" --sensors ${profile} --estimator neuro --duration 6 --trace \"$3\" > /dev/null && \"$2\" \"$3\""
            sh $<TARGET_FILE:windhover-sim> $<TARGET_FILE:windhover-replay>
            ${CMAKE_CURRENT_BINARY_DIR}/replay_sensors_${profile}.log)
  set_tests_properties(replay_sensors_${profile} PROPERTIES LABELS "tools;replay")
endforeach()

# Bad input to every program: unknown flags, non-numeric, NaN, empty and out-of-range values,
# missing/empty/binary/truncated files, output paths in missing directories, full disks; each
# refused with one error line naming it, exit 1..127, no hang, no file left behind.
set(_bad_input_programs)
foreach(_p sim fc plant pil replay wcet campaign train faults qformat canbench faultproxy)
  if(TARGET windhover-${_p})
    list(APPEND _bad_input_programs ${_p}=$<TARGET_FILE:windhover-${_p}>)
  endif()
endforeach()
add_test(NAME tools_bad_input
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.py ${_bad_input_programs})
# Every case has its own 60 s hang bound (bad_input_test.py); the whole run takes 14 s in the
# default tree and 126 s under the sanitizers on an idle machine, and went past 600 s under the
# sanitizers with six other builds on the two cores (load 12): the suite's bound is 1500 s.
set_tests_properties(tools_bad_input PROPERTIES LABELS "tools" TIMEOUT 1500)

# A flight killed with SIGKILL: its trace and CSV are whole up to their last complete line, kept
# under their partial names, and their readers (windhover-replay, windhover-train) say they were cut.
add_test(NAME tools_killed_logs
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/killed_logs_test.py $<TARGET_FILE:windhover-sim>
          $<TARGET_FILE:windhover-replay> $<TARGET_FILE:windhover-train>)
set_tests_properties(tools_killed_logs PROPERTIES LABELS "tools" TIMEOUT 900)

add_subdirectory(io)       # tools/lib/io: the candump log
add_subdirectory(canproc)  # tools/lib/canproc: the two-process drivers, simulated
