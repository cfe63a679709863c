# The flags every flying program takes (windhover-sim, windhover-plant, windhover-fc).
add_library(windhover_cli STATIC scenario_cli.cpp)
target_include_directories(windhover_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_cli PUBLIC windhover_scenario windhover_scenario_file CLI11::CLI11 PRIVATE windhover_warnings)
