# End-to-end tier: the real processes over a real (virtual) CAN bus, vcan0 (and vcan1 for
# windhover-faultproxy's flights between two interfaces).
#
# The suite is one gtest binary run as ONE CTest test through tools/uml/run-in-uml.sh: on a
# kernel with CAN it runs directly on vcan0; on a kernel without (the development and CI
# machines) the script boots user-mode Linux once and runs every test inside that one boot.
# It never skips: without vcan0 and without UML the runner exits 125 and the test fails.
find_package(nlohmann_json 3 REQUIRED)
# The child-process helper of both test binaries below, compiled once.
add_library(windhover_vcan_child_process STATIC child_process.cpp)
target_link_libraries(windhover_vcan_child_process PUBLIC GTest::gtest PRIVATE windhover_warnings)

# Not in a sanitizer build: its test preset leaves out the labels vcan and e2e
# (tests/CMakeLists.txt), so the suite's binary is not built there.
if(NOT WINDHOVER_SANITIZED)
  add_executable(windhover_vcan_tests test_socketcan_port.cpp test_two_process.cpp test_replay_vcan.cpp
    test_bench.cpp test_fault_proxy.cpp)
  target_link_libraries(windhover_vcan_tests PRIVATE windhover_vcan_child_process windhover_canproc windhover_candump windhover_replay windhover_sitl
    nlohmann_json::nlohmann_json GTest::gtest_main windhover_warnings)
  target_compile_definitions(windhover_vcan_tests PRIVATE
    WINDHOVER_BIN_DIR="$<TARGET_FILE_DIR:windhover-fc>"
    WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(windhover_vcan_tests windhover-fc windhover-plant windhover-sim windhover-canbench windhover-replay
    windhover-faultproxy)
  add_test(NAME vcan_suite
    COMMAND ${PROJECT_SOURCE_DIR}/tools/uml/run-in-uml.sh $<TARGET_FILE:windhover_vcan_tests>
            --gtest_color=no)
  # RUN_SERIAL: the real-time flight measures lateness; other tests on the same two cores
  # would be measured with it.
  set_tests_properties(vcan_suite PROPERTIES LABELS "vcan;e2e" TIMEOUT 600 RUN_SERIAL TRUE
    ENVIRONMENT "WINDHOVER_VCAN_REPORT=${CMAKE_CURRENT_BINARY_DIR}/vcan-report.txt")

  # The runner: vcan0 is up where the command runs, and the command's exit status comes back.
  add_test(NAME vcan_runner
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_runner.sh ${PROJECT_SOURCE_DIR}/tools/uml/run-in-uml.sh)
  set_tests_properties(vcan_runner PROPERTIES LABELS "vcan" TIMEOUT 120)
endif()

# The programs' command lines, on the host (no CAN needed): help, bad flags, no CAN.
windhover_test(windhover_process_cli_tests
  SOURCES test_process_cli.cpp
  LIBS windhover_vcan_child_process nlohmann_json::nlohmann_json
  LABELS functional)
target_compile_definitions(windhover_process_cli_tests PRIVATE
  WINDHOVER_BIN_DIR="$<TARGET_FILE_DIR:windhover-fc>")
add_dependencies(windhover_process_cli_tests windhover-fc windhover-plant windhover-canbench)
