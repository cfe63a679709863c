find_package(GTest REQUIRED)
include(GoogleTest)

# windhover_test(NAME SOURCES a.cpp ... LIBS lib ... LABELS unit|functional|math ...)
function(windhover_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main windhover_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests (CMake 3.25) flattens list-valued PROPERTIES, so a second label would
  # be lost. Label the discovered tests from a script CTest includes after the discovery one,
  # which defines ${name}_TESTS.
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${labels_script}"
    "if(${name}_TESTS)\n"
    "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\n"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
endfunction()

add_subdirectory(math)
add_subdirectory(firmware/math)  # the firmware's elementary functions
add_subdirectory(can)
add_subdirectory(hal)
add_subdirectory(unit)
add_subdirectory(nn)
add_subdirectory(estimation)
add_subdirectory(safety)
add_subdirectory(alloc)
if(WINDHOVER_BENCHMARKS)
  add_subdirectory(bench)  # benchmarks, run by hand (not CTest tests)
endif()
add_subdirectory(functional)
add_subdirectory(tools)
add_subdirectory(pil)  # the Cortex-M7 image in QEMU against the host plant (label pil)
add_subdirectory(slurm)  # the campaign as a Slurm job array on a one-node cluster
add_subdirectory(canproc)  # the two-process drivers, simulated
add_subdirectory(wcet)   # windhover-wcet on the host and on the Cortex-M7 image (label wcet)
if(TARGET windhover_hal_socketcan)
  add_subdirectory(vcan)  # end-to-end over vcan0 (label vcan), program command lines (functional)
endif()
