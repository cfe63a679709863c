# Allocation proofs (issue 4): a process-wide counting allocator around a long flight, and
# Eigen's runtime no-malloc guard around the estimators.
# Not in sanitizer builds: the counting allocator replaces malloc/operator new, which the
# sanitizers' runtimes own (under ASan the binary crashes at GoogleTest discovery). The proof runs
# in the default and release builds.
if(NOT WINDHOVER_SANITIZED)
  windhover_test(windhover_alloc_tests
    SOURCES test_no_heap_in_flight.cpp counting_allocator.cpp
    LIBS windhover_runner
    LABELS alloc)
endif()

# Eigen's guard is live only where every object is compiled with EIGEN_RUNTIME_NO_MALLOC and
# without NDEBUG: the asan preset (Debug, -DEIGEN_RUNTIME_NO_MALLOC in its CMAKE_CXX_FLAGS). There
# the test links the estimators' own library, compiled once, and every object agrees on Eigen's
# allocation functions (one definition, guarded). Elsewhere the library has NDEBUG, which turns
# the check into nothing, so the test is not defined there: tools/test.sh runs it at both depths
# (label alloc of the sanitizer stage). check_guard_flags.py proves from the compile commands
# that the estimators' objects (the networks' headers compiled into them) carry the guard;
# EigenNoMallocDeathTest.GuardAbortsOnADynamicAllocation that it fires.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _build_type)
if(CMAKE_CXX_FLAGS MATCHES "-DEIGEN_RUNTIME_NO_MALLOC"
   AND NOT "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_build_type}}" MATCHES "-DNDEBUG")
  windhover_test(windhover_eigen_guard_tests
    SOURCES test_eigen_no_malloc.cpp
    LIBS windhover_estimation
    LABELS alloc)
  find_package(Python3 COMPONENTS Interpreter REQUIRED)
  add_test(NAME eigen_guard_flags
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_guard_flags.py
            ${PROJECT_BINARY_DIR}/compile_commands.json firmware/estimation/)
  set_tests_properties(eigen_guard_flags PROPERTIES LABELS "alloc;asan_quick")
endif()
