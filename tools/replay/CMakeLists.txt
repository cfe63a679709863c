# Offline trace replay through the flight task (windhover-replay) and the trace header that
# windhover-sim --trace writes.
add_library(windhover_replay STATIC replay.cpp trace_header.cpp)
target_include_directories(windhover_replay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_replay PUBLIC windhover_runner windhover_cli windhover_candump nlohmann_json::nlohmann_json
  PRIVATE windhover_warnings)

# The replay's target on the flight image in QEMU (--target cortex-m7).
add_library(windhover_replay_image STATIC image_target.cpp)
target_link_libraries(windhover_replay_image PUBLIC windhover_replay windhover_pil PRIVATE windhover_warnings)

# windhover-replay's command line, apart from the replay (tests/fuzz fuzzes it).
add_library(windhover_replay_options STATIC options.cpp)
target_link_libraries(windhover_replay_options PUBLIC windhover_cli windhover_candump PRIVATE windhover_warnings)

add_executable(windhover-replay main.cpp)
target_link_libraries(windhover-replay PRIVATE windhover_replay_options windhover_replay windhover_replay_image windhover_weights CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
# The images the cortex-m7 and cortex-m4f presets build are found under the source tree.
target_compile_definitions(windhover-replay PRIVATE WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
