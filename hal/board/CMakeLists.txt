# Board support (firmware-only builds: the cortex-m7 / cortex-m4f presets). Nothing of
# firmware/: the images that wire the flight code to it are in firmware/image.

# Board runtime: start-up, linker script, UART, SysTick, semihosting. A library so that other
# programs for these boards (firmware/image: the flight and timing images, probes) link it.
add_library(windhover_board_mps2 STATIC mps2/board.cpp mps2/board_hooks.cpp)
target_include_directories(windhover_board_mps2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_board_mps2 PUBLIC windhover_hal_slcan
  PRIVATE windhover_firmware_flags windhover_warnings)
target_link_options(windhover_board_mps2 INTERFACE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2/mps2.ld -Wl,-Map=$<TARGET_PROPERTY:NAME>.map)
set_property(TARGET windhover_board_mps2 APPEND PROPERTY INTERFACE_LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/mps2/mps2.ld)
