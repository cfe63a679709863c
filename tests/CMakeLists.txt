find_package(GTest REQUIRED)
include(GoogleTest)

# windhover_test(NAME SOURCES a.cpp ... LIBS lib ... LABELS unit|functional|math ...)
# An executable whose labels hold unit, math or alloc joins windhover_unit_suites, the target
# tools/test.sh builds for its sanitizer stage at the contributor's depth.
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
  if(T_LABELS MATCHES "(^|;)(unit|math|alloc)(;|$)")
    set_property(GLOBAL APPEND PROPERTY WINDHOVER_UNIT_SUITES ${name})
  endif()
endfunction()

# A sanitizer build (the asan preset) defines only the tests its test preset runs: not the
# user-mode Linux suite, the Cortex-M7 image's tests, windhover-wcet's or the Slurm array's
# (labels vcan, e2e, pil, image, wcet, slurm; docs/sanitizers.md says why), so it does not build
# windhover_vcan_tests either.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  set(WINDHOVER_SANITIZED ON)
else()
  set(WINDHOVER_SANITIZED OFF)
endif()

add_subdirectory(math)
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
if(NOT WINDHOVER_SANITIZED)
  add_subdirectory(pil)  # the Cortex-M7 image in QEMU against the host plant (label pil)
  add_subdirectory(slurm)  # the campaign as a Slurm job array on a one-node cluster
  add_subdirectory(wcet)   # windhover-wcet on the host and on the Cortex-M7 image (label wcet)
endif()
add_subdirectory(canproc)  # the two-process drivers, simulated
if(TARGET windhover_hal_socketcan)
  add_subdirectory(vcan)  # end-to-end over vcan0 (label vcan), program command lines (functional)
endif()

# Every executable the labels unit, math and alloc run (windhover_test above, and
# windhover-qformat for the docs check of tests/math).
get_property(unit_suites GLOBAL PROPERTY WINDHOVER_UNIT_SUITES)
if(TARGET windhover-qformat)
  list(APPEND unit_suites windhover-qformat)
endif()
add_custom_target(windhover_unit_suites)
add_dependencies(windhover_unit_suites ${unit_suites})
