# windhover_safety: the failsafe state machine and the tick guard (what a tick controls from
# when its sensor data is late, missing or unusable).
add_library(windhover_safety STATIC failsafe.cpp tick_guard.cpp)
target_link_libraries(windhover_safety
  PUBLIC windhover_can
  PRIVATE windhover_firmware_flags windhover_warnings)
