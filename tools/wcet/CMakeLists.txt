# windhover-wcet: worst-case timing of the flight task on the host and on the Cortex-M7 image.
add_library(windhover_wcet STATIC stream.cpp replay.cpp host_timing.cpp target.cpp)
target_include_directories(windhover_wcet PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_wcet PUBLIC windhover_runner windhover_cli CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE windhover_warnings)

# windhover-wcet's command line, apart from the timing (tests/fuzz fuzzes it).
add_library(windhover_wcet_options STATIC options.cpp)
target_include_directories(windhover_wcet_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_wcet_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-wcet main.cpp)
target_link_libraries(windhover-wcet PRIVATE windhover_wcet_options windhover_wcet windhover_warnings)
