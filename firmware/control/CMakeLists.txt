add_library(windhover_control STATIC position_law.cpp attitude_controller.cpp mixer.cpp
  hold_descent.cpp bumpless.cpp)
target_link_libraries(windhover_control
  PUBLIC windhover_math
  PRIVATE windhover_firmware_flags windhover_warnings)
