# windhover-train's command line, apart from the training (tests/fuzz fuzzes it).
add_library(windhover_train_options STATIC options.cpp)
target_link_libraries(windhover_train_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-train main.cpp)
target_link_libraries(windhover-train PRIVATE windhover_train_options windhover_train windhover_cli CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
