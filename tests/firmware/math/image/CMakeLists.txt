# windhover-elementary-probe (firmware-only builds, the cortex-m7 / cortex-m4f presets): the
# firmware's elementary functions on the image, for the host test that compares them bit for
# bit (tests/firmware/math/test_elementary_image.cpp) and their cost next to newlib's.
add_executable(windhover-elementary-probe elementary_probe.cpp)
set_target_properties(windhover-elementary-probe PROPERTIES SUFFIX ".elf")
target_link_libraries(windhover-elementary-probe PRIVATE windhover_math windhover_board_mps2
  windhover_firmware_flags windhover_warnings)
