# The failsafe's and the faults' summary keys (also windhover-fc's).
add_library(windhover_failsafe_summary STATIC failsafe_summary.cpp)
target_include_directories(windhover_failsafe_summary PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_failsafe_summary
  PUBLIC windhover_flight windhover_faults nlohmann_json::nlohmann_json PRIVATE windhover_warnings)

# The plant's half (PlantRig), the lockstep runner (firmware and plant on an in-memory bus),
# its metrics and the flight summary: shared by windhover-sim, the campaign, windhover-plant
# and the functional tests.
add_library(windhover_runner STATIC plant_rig.cpp lockstep_flight.cpp metrics.cpp summary.cpp)
target_include_directories(windhover_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_runner
  PUBLIC windhover_scenario windhover_failsafe_summary windhover_sitl windhover_hal_mem
         nlohmann_json::nlohmann_json
  PRIVATE windhover_warnings)
