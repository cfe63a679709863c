# sitl/: the plant (rigid body, rotors, ESCs, wind, payload), the plant node on the bus, the
# fault layer. test_rotor_map.cpp pins the firmware's mixer against the plant's rotor map.
windhover_test(windhover_sitl_tests
  SOURCES test_plant.cpp test_esc.cpp test_rotor_map.cpp test_rigid_body.cpp test_wind.cpp
          test_fault_spec.cpp test_fault_injector.cpp test_plant_node.cpp test_sensors.cpp test_ground.cpp
          test_sensor_node.cpp test_sensor_faults.cpp
  LIBS windhover_sitl windhover_faults windhover_control windhover_hal_mem
  LABELS unit)

# Issue 22: the ESC link cut from 3 s ends with the vehicle on the ground, z never below 0 in
# the CSV, and the JSON's ground block.
add_test(NAME sitl_ground_landing
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/ground_landing_test.py $<TARGET_FILE:windhover-sim>)
set_tests_properties(sitl_ground_landing PROPERTIES LABELS "sitl;functional" TIMEOUT 120)
