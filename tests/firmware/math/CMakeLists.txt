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

# Unit tests of firmware/math's elementary functions (docs/floating-point.md): accuracy against
# a long double reference per function and domain, the edges. The same functions on the
# Cortex-M7 image, bit for bit: math.elementary_image_equals_host below.
windhover_test(windhover_elementary_tests
  SOURCES test_elementary.cpp
  LIBS windhover_math
  LABELS "unit;math")

# The same functions on the Cortex-M7 image in QEMU, bit for bit against the host's, one test per
# function, and their instruction counts next to newlib's (printed). The probe is built in the
# cortex-m7 preset's tree by the fixture (configured first when missing).
find_program(WINDHOVER_QEMU_SYSTEM_ARM qemu-system-arm)
if(WINDHOVER_QEMU_SYSTEM_ARM)
  add_executable(windhover_elementary_image_tests test_elementary_image.cpp)
  target_link_libraries(windhover_elementary_image_tests PRIVATE windhover_math GTest::gtest_main
    windhover_warnings)
  add_test(NAME math.elementary_probe_build
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_probe.sh cortex-m7)
  set_tests_properties(math.elementary_probe_build PROPERTIES LABELS "math;image" TIMEOUT 1200
    FIXTURES_SETUP elementary_probe_m7)
  add_test(NAME math.elementary_image_equals_host COMMAND windhover_elementary_image_tests)
  set_tests_properties(math.elementary_image_equals_host PROPERTIES LABELS "math;image;pil" TIMEOUT 300
    FIXTURES_REQUIRED elementary_probe_m7
    ENVIRONMENT "WINDHOVER_ELEMENTARY_PROBE=${PROJECT_SOURCE_DIR}/build-cortex-m7/bin/windhover-elementary-probe.elf;WINDHOVER_QEMU=${WINDHOVER_QEMU_SYSTEM_ARM};WINDHOVER_BOARD=mps2-an500")
endif()
