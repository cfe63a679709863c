# Scenario files (TOML, docs/scenario-format.md), read with Debian's toml++.
find_package(tomlplusplus REQUIRED)
add_library(windhover_scenario_file STATIC scenario_file.cpp)
target_include_directories(windhover_scenario_file PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_scenario_file PUBLIC windhover_scenario PRIVATE tomlplusplus::tomlplusplus windhover_warnings)
