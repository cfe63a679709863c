# windhover-qformat: prints the Markdown table of the fixed-point formats and saturating
# conversions (range, resolution, rounding, saturation), computed from firmware/math.
# `--check FILE` fails when FILE's marked block differs; `--update FILE` rewrites it.
add_executable(windhover-qformat main.cpp)
target_link_libraries(windhover-qformat PRIVATE windhover_math CLI11::CLI11 windhover_warnings)
