# windhover-replay's command line, apart from the replay (tests/fuzz fuzzes it).
add_library(windhover_replay_options STATIC options.cpp)
target_link_libraries(windhover_replay_options PUBLIC windhover_cli windhover_candump PRIVATE windhover_warnings)

add_executable(windhover-replay main.cpp)
target_link_libraries(windhover-replay PRIVATE windhover_replay_options windhover_replay_report windhover_weights windhover_image_path CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
