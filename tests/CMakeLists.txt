find_package(GTest REQUIRED)
include(GoogleTest)

# The contributor's sanitizer stage (tools/test.sh without --full): the firmware's math, network,
# estimator and CAN suites and the Eigen no-malloc guard. Their tests get the label asan_quick
# and the target windhover_asan_quick builds exactly those executables (and windhover-qformat for
# the math docs check), so the stage never runs a stale binary of an earlier full build. Not every
# unit-labelled executable: the tools layer's pull in most of the asan tree (docs/sanitizers.md).
set(WINDHOVER_ASAN_QUICK windhover_math_tests windhover_nn_tests windhover_estimation_tests
  windhover_can_tests windhover_candump_tests windhover_eigen_guard_tests windhover_elementary_tests)

# The longest gtest tests, as a regex on the test name and their measured wall time [s]
# (`ctest --preset default -L functional -LE slurm -j2`, RelWithDebInfo, two shared cores), given
# to CTest as COST: CTest starts the costliest first, so a parallel run does not end on one long
# flight alone. A tree that has run its tests has its own Testing/Temporary/CTestCostData.txt;
# a fresh clone has none, and without COST CTest starts the tests in their order, the neural
# flights last but one folder.
set(WINDHOVER_TEST_COSTS
  "^PaperExperiments/NeuroTables[.]" 10
  "^NeuroStability[.]" 8
  "WarmStart[.]" 5
  "^NeuroPayloadStep[.]" 4)

# windhover_test(NAME SOURCES a.cpp ... LIBS lib ... LABELS unit|functional|math ...)
function(windhover_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(name IN_LIST WINDHOVER_ASAN_QUICK)
    list(APPEND T_LABELS asan_quick)
    set_property(GLOBAL APPEND PROPERTY WINDHOVER_ASAN_QUICK_TARGETS ${name})
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main windhover_warnings)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  # gtest_discover_tests (CMake 3.25) flattens list-valued PROPERTIES, so a second label would
  # be lost. Label the discovered tests from a script CTest includes after the discovery one,
  # which defines ${name}_TESTS; the same script gives the long ones their COST.
  set(labels_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  set(cost_lines "")
  set(costs ${WINDHOVER_TEST_COSTS})
  while(costs)
    list(POP_FRONT costs regex cost)
    string(APPEND cost_lines
      "  foreach(t IN LISTS ${name}_TESTS)\n"
      "    if(t MATCHES \"${regex}\")\n"
      "      set_tests_properties(\"\${t}\" PROPERTIES COST ${cost})\n"
      "    endif()\n"
      "  endforeach()\n")
  endwhile()
  file(WRITE "${labels_script}"
    "if(${name}_TESTS)\n"
    "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\n"
    "${cost_lines}"
    "endif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_script}")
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

# Laid out like the code: tests/firmware/<folder> for firmware/<folder>, tests/hal, tests/sitl,
# tests/tools (with tools/lib's folders below it). The suites that exercise the whole system keep
# folders of their own: alloc, functional, pil, wcet, slurm, vcan, fuzz, bench; the tiers are
# CTest labels (unit, functional, e2e/vcan, ...).
add_subdirectory(firmware)
add_subdirectory(hal)
add_subdirectory(sitl)
add_subdirectory(alloc)
add_subdirectory(house)  # what each layer may include (label house)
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
if(TARGET windhover_hal_socketcan)
  add_subdirectory(vcan)  # end-to-end over vcan0 (label vcan), program command lines (functional)
endif()

# The executables of the contributor's sanitizer stage (WINDHOVER_ASAN_QUICK, above).
get_property(asan_quick GLOBAL PROPERTY WINDHOVER_ASAN_QUICK_TARGETS)
if(TARGET windhover-qformat)
  list(APPEND asan_quick windhover-qformat)
endif()
add_custom_target(windhover_asan_quick)
add_dependencies(windhover_asan_quick ${asan_quick})
