# windhover-nav-cost-probe (firmware-only builds): the EKF's stages counted in instructions on the
# Cortex-M7 image in QEMU (tests/firmware/nav/nav_cost_m7.sh).
add_executable(windhover-nav-cost-probe nav_cost_probe.cpp)
set_target_properties(windhover-nav-cost-probe PROPERTIES SUFFIX ".elf")
target_link_libraries(windhover-nav-cost-probe PRIVATE windhover_nav windhover_board_mps2
  windhover_firmware_flags windhover_warnings)
