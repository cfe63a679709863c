# Worst-case timing of the flight task (windhover-wcet): the stream that forces every estimator
# phase, its replay, the host's timing and the Cortex-M7 image target.
add_library(windhover_wcet STATIC stream.cpp replay.cpp host_timing.cpp host_report.cpp callgrind_tick.cpp target.cpp)
target_include_directories(windhover_wcet PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_wcet PUBLIC windhover_runner windhover_cli windhover_image_path windhover_pil CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE windhover_warnings)
