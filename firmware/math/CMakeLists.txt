# windhover_math: header-only, constexpr where it can be, no heap, no exceptions.
#   guarded.hpp  - guarded division, asin/acos, sqrt, angle wrap, clamp, rate limit
#   saturate.hpp - saturating float -> integer conversions (every codec width)
#   fixed.hpp    - Q-format fixed point (q15, q31, q16_16, ...) with saturating arithmetic
add_library(windhover_math INTERFACE)
target_include_directories(windhover_math INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_features(windhover_math INTERFACE cxx_std_20)
