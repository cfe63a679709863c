# windhover-canbench's command line, apart from the benchmark (tests/fuzz fuzzes it).
add_library(windhover_canbench_options STATIC options.cpp)
target_link_libraries(windhover_canbench_options PUBLIC windhover_cli_core PRIVATE windhover_warnings)

add_executable(windhover-canbench main.cpp)
target_link_libraries(windhover-canbench PRIVATE windhover_canbench_options windhover_canbench
  nlohmann_json::nlohmann_json windhover_warnings)
