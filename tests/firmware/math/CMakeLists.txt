# Unit tests of firmware/math (fixed point, saturating conversions, guarded operations).
# Run alone with `ctest -L math`; under the sanitizers with the asan preset.
windhover_test(windhover_math_tests
  SOURCES test_fixed.cpp test_saturate.cpp test_guarded.cpp
  LIBS windhover_math
  LABELS "unit;math")

# GCC's -fsanitize=undefined leaves out float-cast-overflow, the very UB this code exists to
# avoid (out-of-range float -> int). Add it to the math tests in a sanitizer build.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  target_compile_options(windhover_math_tests PRIVATE -fsanitize=float-cast-overflow)
  target_link_options(windhover_math_tests PRIVATE -fsanitize=float-cast-overflow)
endif()

# Compile-only: the headers under the firmware's flags (no exceptions, no RTTI).
add_library(windhover_math_firmware_check OBJECT firmware_flags_check.cpp)
target_link_libraries(windhover_math_firmware_check
  PRIVATE windhover_math windhover_firmware_flags windhover_warnings)
add_dependencies(windhover_math_tests windhover_math_firmware_check)

# docs/fixed-point.md must hold exactly the table windhover-qformat prints now.
if(TARGET windhover-qformat)
  add_test(NAME windhover_qformat_docs
           COMMAND windhover-qformat --check ${PROJECT_SOURCE_DIR}/docs/fixed-point.md)
  set_tests_properties(windhover_qformat_docs PROPERTIES LABELS "unit;math;docs")
endif()
