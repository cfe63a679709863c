# Offline trace replay through the flight task (windhover-replay).
add_library(windhover_replay STATIC replay.cpp)
target_include_directories(windhover_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_replay PUBLIC windhover_runner windhover_cli windhover_candump windhover_trace_header
  nlohmann_json::nlohmann_json
  PRIVATE windhover_input_file windhover_warnings)

# The replay's target on the flight image in QEMU (--target cortex-m7).
add_library(windhover_replay_image STATIC image_target.cpp)
target_link_libraries(windhover_replay_image PUBLIC windhover_replay windhover_pil PRIVATE windhover_warnings)

# What windhover-replay prints (and its --plant-side file).
add_library(windhover_replay_report STATIC replay_report.cpp)
target_include_directories(windhover_replay_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_replay_report PUBLIC windhover_replay_image PRIVATE nlohmann_json::nlohmann_json
  windhover_warnings)
