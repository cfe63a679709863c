# windhover-pil's command line, apart from the flight (tests/fuzz fuzzes it).
add_library(windhover_pil_options STATIC options.cpp)
target_link_libraries(windhover_pil_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-pil main.cpp)
target_link_libraries(windhover-pil PRIVATE windhover_pil_options windhover_pil windhover_cli windhover_runner
  windhover_candump CLI11::CLI11 nlohmann_json::nlohmann_json windhover_warnings)
