# windhover-wcet-image: the flight task (windhover_flight, as in the flight image) timed on the
# Cortex-M7 in QEMU by windhover-wcet --target cortex-m7, on the board runtime
# (hal/board/mps2: start-up, FPGAIO counter, semihosting files). Cortex-M7 board only: the
# host tool runs it on mps2-an500.
if(WINDHOVER_BOARD STREQUAL "mps2-an500")
  add_executable(windhover-wcet-image wcet_image.cpp)
  set_target_properties(windhover-wcet-image PROPERTIES SUFFIX ".elf")
  target_link_libraries(windhover-wcet-image PRIVATE windhover_flight windhover_board_mps2
    windhover_firmware_flags windhover_warnings)
  # The image's libm against the host's, bit for bit (tools/scripts/wcet/libm_compare.py).
  add_executable(windhover-libm-probe libm_probe.cpp)
  set_target_properties(windhover-libm-probe PROPERTIES SUFFIX ".elf")
  target_link_libraries(windhover-libm-probe PRIVATE windhover_board_mps2 windhover_firmware_flags
    windhover_warnings)
endif()
