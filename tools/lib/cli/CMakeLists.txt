# The number and file-name checks and the parse helper every program's command line uses.
add_library(windhover_cli_core STATIC checks.cpp cli_parse.cpp)
target_include_directories(windhover_cli_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_cli_core PUBLIC CLI11::CLI11 windhover_input_file PRIVATE windhover_warnings)

# --fault SPEC (windhover-faultproxy and the flying programs).
add_library(windhover_cli_faults STATIC fault_cli.cpp)
target_include_directories(windhover_cli_faults PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_cli_faults PUBLIC windhover_cli_core windhover_faults CLI11::CLI11
  PRIVATE windhover_warnings)

# The flags every flying program takes (windhover-sim, windhover-plant, windhover-fc).
add_library(windhover_cli STATIC scenario_cli.cpp)
target_include_directories(windhover_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_cli PUBLIC windhover_cli_core windhover_cli_faults windhover_scenario windhover_scenario_file CLI11::CLI11 PRIVATE windhover_warnings)
