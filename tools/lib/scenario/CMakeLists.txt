# What a flight is (Scenario) and the firmware's half of it (flight_config): no plant, so
# windhover-fc links it alone.
add_library(windhover_scenario STATIC scenario.cpp)
target_include_directories(windhover_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_scenario PUBLIC windhover_flight windhover_faults PRIVATE windhover_warnings)

# Scenario files (TOML, docs/scenario-format.md), read with Debian's toml++.
find_package(tomlplusplus REQUIRED)
add_library(windhover_scenario_file STATIC scenario_file.cpp)
target_include_directories(windhover_scenario_file PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_scenario_file PUBLIC windhover_scenario PRIVATE tomlplusplus::tomlplusplus windhover_input_file windhover_warnings)
