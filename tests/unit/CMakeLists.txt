windhover_test(windhover_unit_tests
  SOURCES test_pid.cpp test_position_law.cpp test_mixer.cpp test_plant.cpp test_trajectory.cpp
          test_memory_bus.cpp test_esc.cpp test_rotor_map.cpp test_rigid_body.cpp
          test_attitude_controller.cpp test_trajectory_components.cpp test_wind.cpp
          test_fault_spec.cpp test_fault_injector.cpp
          test_plant_node.cpp test_hold_descent.cpp test_bumpless.cpp
  LIBS windhover_control windhover_sitl windhover_trajectory windhover_hal_mem
  LABELS unit)
