# windhover-qformat: prints the Markdown table of the fixed-point formats and saturating
# conversions (range, resolution, rounding, saturation), computed from firmware/math.
# `--check FILE` fails when FILE's marked block differs; `--update FILE` rewrites it.
# Its command line, apart from the table (tests/fuzz fuzzes it):
add_library(windhover_qformat_options STATIC options.cpp)
target_link_libraries(windhover_qformat_options PUBLIC windhover_cli_core PRIVATE windhover_warnings)

add_executable(windhover-qformat main.cpp)
target_link_libraries(windhover-qformat PRIVATE windhover_qformat_options windhover_report windhover_cli_core windhover_warnings)
