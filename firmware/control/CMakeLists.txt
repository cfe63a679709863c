add_library(windhover_control STATIC position_law.cpp attitude_controller.cpp mixer.cpp)
target_link_libraries(windhover_control
  PUBLIC windhover_math
  PRIVATE windhover_firmware_flags windhover_warnings)
