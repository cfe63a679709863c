# windhover_math: header-only, constexpr where it can be, no heap, no exceptions.
#   guarded.hpp  - guarded division, asin/acos, sqrt, angle wrap, clamp, rate limit
#   saturate.hpp - saturating float -> integer conversions (every codec width)
#   real.hpp     - Real, the flight code's scalar type (WINDHOVER_REAL: double or float)
#   fixed.hpp    - Q-format fixed point (q15, q31, q16_16, ...) with saturating arithmetic
#   elementary.hpp - the firmware's own exp, tanh, sin, cos, asin, acos: the same bits on every
#                  target (docs/floating-point.md); compiled once, in windhover_elementary
add_library(windhover_elementary STATIC elementary.cpp)
target_include_directories(windhover_elementary PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(windhover_elementary PUBLIC cxx_std_20)
target_link_libraries(windhover_elementary PRIVATE windhover_firmware_flags windhover_warnings)

add_library(windhover_math INTERFACE)
target_include_directories(windhover_math INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(windhover_math INTERFACE cxx_std_20)
target_link_libraries(windhover_math INTERFACE windhover_elementary)

set(WINDHOVER_REAL double CACHE STRING "Scalar type of the flight code: double or float")
set_property(CACHE WINDHOVER_REAL PROPERTY STRINGS double float)
if(WINDHOVER_REAL STREQUAL "float")
  target_compile_definitions(windhover_math INTERFACE WINDHOVER_REAL_IS_FLOAT)
elseif(NOT WINDHOVER_REAL STREQUAL "double")
  message(FATAL_ERROR "WINDHOVER_REAL must be double or float, not '${WINDHOVER_REAL}'")
endif()
