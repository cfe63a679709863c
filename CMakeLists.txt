cmake_minimum_required(VERSION 3.25)
project(windhover VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

# A compiler cache for the host builds (on in the host presets; off for the images, whose stack
# report reads the compiler's .su and .ci files, which a cache hit would not write). Paths under
# the source tree are hashed relative to it and the build directory is not hashed, so a fresh
# clone hits what another checkout compiled.
option(WINDHOVER_CCACHE "Compile through ccache when it is installed" OFF)
if(WINDHOVER_CCACHE)
  find_program(WINDHOVER_CCACHE_PROGRAM ccache)
  if(WINDHOVER_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
        CCACHE_NOHASHDIR=1 CCACHE_SLOPPINESS=pch_defines,time_macros,include_file_mtime,include_file_ctime
        ${WINDHOVER_CCACHE_PROGRAM})
  else()
    message(STATUS "WINDHOVER_CCACHE: ccache not found, compiling without a cache")
  endif()
endif()

# Warnings are errors in the presets developers and CI use (CMakePresets.json), not in a plain
# user build: another compiler version's false positive must not break a packager's build.
option(WINDHOVER_WERROR "Treat warnings on project code as errors" OFF)
# Firmware-only: firmware/ and the HAL interfaces with Eigen alone (no CLI11, nlohmann-json,
# GoogleTest or plant), plus the board runtime and image. On by default when cross-compiling.
option(WINDHOVER_FIRMWARE_ONLY "Build only the firmware and the target image" ${CMAKE_CROSSCOMPILING})
if(WINDHOVER_FIRMWARE_ONLY)
  set(WINDHOVER_BUILD_TESTS OFF CACHE BOOL "Build the GoogleTest suites" FORCE)
endif()
# Fuzzing (preset fuzz, docs/fuzzing.md): the libFuzzer targets of tests/fuzz and the libraries
# they exercise, with clang; no GoogleTest suite.
option(WINDHOVER_FUZZ "Build the libFuzzer targets (tests/fuzz) instead of the test suites" OFF)
if(WINDHOVER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WINDHOVER_FUZZ needs clang (libFuzzer): use `cmake --preset fuzz`")
  endif()
  set(WINDHOVER_BUILD_TESTS OFF CACHE BOOL "Build the GoogleTest suites" FORCE)
endif()
option(WINDHOVER_BUILD_TESTS "Build the GoogleTest suites" ON)
# The benchmarks (tests/bench; run by hand, quoted in docs/timing.md). Off in the asan preset:
# they are not tests, and a sanitizer's timings mean nothing.
option(WINDHOVER_BENCHMARKS "Build the benchmarks of tests/bench" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# One evaluation order of Eigen's kernels on every target (docs/floating-point.md): the Cortex-M
# parts have no SIMD that Eigen uses, so the host does without its SSE2 packets too (a packet
# reduction sums in another order than the scalar loop). Defined for every target of the build,
# not only the firmware's: the macro changes Eigen's alignment, and every translation unit must
# see the same types and the same template instances.
add_compile_definitions(EIGEN_DONT_VECTORIZE)

# Warnings for project code only (third-party headers come in as SYSTEM).
add_library(windhover_warnings INTERFACE)
target_compile_options(windhover_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wdouble-promotion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
  $<$<BOOL:${WINDHOVER_WERROR}>:-Werror>)

# Firmware code: no exceptions, no RTTI, as on the target. One floating-point contract on every
# target (docs/floating-point.md): no contraction of a*b+c into a fused multiply-add (the
# Cortex-M7's FPU has one, x86-64 without -mfma not, so contraction made the image's results
# differ from the host's), and no errno from math functions (sqrt stays the FPU's instruction).
add_library(windhover_firmware_flags INTERFACE)
target_compile_options(windhover_firmware_flags INTERFACE -fno-exceptions -fno-rtti
  -ffp-contract=off -fno-math-errno)
target_compile_definitions(windhover_firmware_flags INTERFACE EIGEN_NO_IO EIGEN_MPL2_ONLY)
if(WINDHOVER_FIRMWARE_ONLY)
  # The image: no Eigen asserts (they reach stdio), per-function stack use and call graphs for
  # the stack report (tools/cmake/image_report.py).
  target_compile_definitions(windhover_firmware_flags INTERFACE EIGEN_NO_DEBUG)
  target_compile_options(windhover_firmware_flags INTERFACE -fstack-usage -fcallgraph-info=su)
endif()

if(WINDHOVER_FIRMWARE_ONLY)
  enable_testing()  # the images' link proof and boot test (firmware/image)
endif()
add_subdirectory(hal)
add_subdirectory(firmware)  # with firmware/image: the images in firmware-only builds
if(WINDHOVER_FIRMWARE_ONLY)
  add_subdirectory(hal/board)  # board support: start-up, linker script, UART, semihosting
  add_subdirectory(tests/firmware/math/image)  # the elementary functions on the image
  add_subdirectory(tests/firmware/nav/image)   # the EKF's stages counted on the image
  return()
endif()
add_subdirectory(sitl)
add_subdirectory(tools)

if(WINDHOVER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WINDHOVER_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
