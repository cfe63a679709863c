# windhover_can: the one CAN frame codec (DroneCAN ESC/NodeStatus, multi-frame transfers and the
# sensor messages, E2E-protected sensor frames),
# linked by the flight firmware and by the plant.
add_library(windhover_can STATIC
  dronecan.cpp
  dsdl_bits.cpp
  esc_scaling.cpp
  mocap_frames.cpp
  sensor_frames.cpp
  sensor_messages.cpp
  status_frame.cpp
  transfer.cpp)
target_link_libraries(windhover_can
  PUBLIC windhover_math windhover_hal_api
  PRIVATE windhover_firmware_flags windhover_warnings)
