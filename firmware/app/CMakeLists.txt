add_library(windhover_flight STATIC flight_task.cpp nav_input.cpp period_recorder.cpp)
target_link_libraries(windhover_flight
  PUBLIC windhover_can windhover_control windhover_trajectory windhover_estimation windhover_nav windhover_safety
         windhover_hal_api
  PRIVATE windhover_firmware_flags windhover_warnings)
