# Allocation proofs (issue 4): a process-wide counting allocator around a long flight, and
# Eigen's runtime no-malloc guard around the estimators.
# Not in sanitizer builds: the counting allocator replaces malloc/operator new, which the
# sanitizers' runtimes own (under ASan the binary crashes at GoogleTest discovery). The proof runs
# in the default and release builds; the eigen guard below runs everywhere.
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize=")
  windhover_test(windhover_alloc_tests
    SOURCES test_no_heap_in_flight.cpp counting_allocator.cpp
    LIBS windhover_runner
    LABELS alloc)
endif()

# The estimator sources compiled into the test itself, with Eigen's guard and assertions on
# (the library build has NDEBUG, which turns Eigen's check into nothing).
get_target_property(estimation_sources windhover_estimation SOURCES)
get_target_property(estimation_dir windhover_estimation SOURCE_DIR)
list(TRANSFORM estimation_sources PREPEND "${estimation_dir}/")
windhover_test(windhover_eigen_guard_tests
  SOURCES test_eigen_no_malloc.cpp ${estimation_sources}
  LIBS windhover_nn windhover_math Eigen3::Eigen windhover_firmware_flags
  LABELS alloc)
target_compile_definitions(windhover_eigen_guard_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(windhover_eigen_guard_tests PRIVATE -UNDEBUG)
