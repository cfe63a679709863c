# The plant: dynamics, payload and wind models, sensor model, ESCs, and the node that speaks CAN.
add_library(windhover_sitl STATIC rotor_map.cpp rigid_body.cpp payload.cpp wind_profile.cpp plant.cpp esc.cpp
  plant_node.cpp sensors/noise_process.cpp sensors/rotation.cpp sensors/imu.cpp sensors/aiding.cpp
  sensors/sensor_suite.cpp sensors/sensor_faults.cpp ground.cpp sensor_node.cpp)
target_include_directories(windhover_sitl PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_sitl PUBLIC windhover_can windhover_hal_api windhover_faults
  PRIVATE windhover_warnings)

# Fault injection on a CAN link (--fault): the specs and the injecting port. No plant in it, so
# windhover-fc links it alone.
add_library(windhover_faults STATIC fault_spec.cpp fault_injector.cpp)
target_include_directories(windhover_faults PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_faults PUBLIC windhover_can windhover_hal_api
  PRIVATE windhover_warnings)
