# Board runtimes and the flight image (firmware-only builds: the cortex-m7 / cortex-m4f presets).
set(WINDHOVER_BOARD "mps2-an500" CACHE STRING "QEMU board the image is for: mps2-an500 or mps2-an386")
# The offline training's rank update goes through Eigen's blocked product, which puts its
# ~95 KiB blocking workspace on the stack (docs/cortex-m.md); the board reserves 128 KiB.
set(WINDHOVER_STACK_BUDGET 102400)  # largest stack one control tick may use [bytes]
find_program(WINDHOVER_QEMU qemu-system-arm)

# Board runtime: start-up, linker script, UART, SysTick, semihosting. A library so that other
# programs for these boards (timing probes) reuse it.
add_library(windhover_board_mps2 STATIC mps2/board.cpp)
target_include_directories(windhover_board_mps2 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_board_mps2 PUBLIC windhover_hal_slcan
  PRIVATE windhover_firmware_flags windhover_warnings)
target_link_options(windhover_board_mps2 INTERFACE
  -T${CMAKE_CURRENT_SOURCE_DIR}/mps2/mps2.ld -Wl,-Map=$<TARGET_PROPERTY:NAME>.map)
set_property(TARGET windhover_board_mps2 APPEND PROPERTY INTERFACE_LINK_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/mps2/mps2.ld)

# The flight image.
add_executable(windhover-fw mps2/flight_image.cpp)
set_target_properties(windhover-fw PROPERTIES SUFFIX ".elf")
target_link_libraries(windhover-fw PRIVATE windhover_image_config windhover_flight
  windhover_board_mps2 windhover_firmware_flags windhover_warnings)

# Negative control of the heap proof: calls new and keeps the pointer. It must fail to link
# (the link proof test builds it and checks why); never part of the default build.
add_executable(windhover-heap-control EXCLUDE_FROM_ALL mps2/heap_control.cpp)
set_target_properties(windhover-heap-control PROPERTIES SUFFIX ".elf")
target_link_libraries(windhover-heap-control PRIVATE windhover_board_mps2 windhover_firmware_flags)

# Sizes, worst stack depth of one tick (budget enforced), and the heap proof.
add_custom_command(TARGET windhover-fw POST_BUILD
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/cmake/image_report.py
          --image $<TARGET_FILE:windhover-fw> --size ${CMAKE_SIZE} --nm ${CMAKE_NM}
          --objdump ${CMAKE_OBJDUMP}
          --objects ${PROJECT_BINARY_DIR}
          # The other images' own objects (the timing image has its own app_main).
          --exclude-objects "windhover-wcet-image[.]dir|windhover-heap-control[.]dir"
          --root _ZN9windhover3app10FlightTask4stepEv
          --entry board_start --isr systick_handler --isr uart0_rx_handler
          --budget ${WINDHOVER_STACK_BUDGET}
          # The image's CanPort is the SLCAN port; its SerialLink the UART. The stage probe
          # (timing builds) is not set in the flight image. The start-up's call through
          # .init_array has no target (the image has no static constructors; checked).
          --indirect "FlightTask|EstimatorBank|app_main=_ZN9windhover3hal9SlcanPort(4send|7receive)E"
          --indirect "SlcanPort|app_main=_ZN9windhover5board4Uart(9read_byte|5write)E"
          --indirect "board_start=-"
          --out ${PROJECT_BINARY_DIR}/image-report.json
  VERBATIM)

add_test(NAME image.link_proof
  COMMAND ${PROJECT_SOURCE_DIR}/tools/cmake/link_proof.sh $<TARGET_FILE:windhover-fw>
          ${CMAKE_NM} ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
set_tests_properties(image.link_proof PROPERTIES LABELS "image")

if(WINDHOVER_QEMU)
  # The image boots, reads its configuration and closes cleanly when told (no plant).
  add_test(NAME image.boot_and_close
    COMMAND ${PROJECT_SOURCE_DIR}/tools/cmake/boot_test.sh ${WINDHOVER_QEMU} ${WINDHOVER_BOARD}
            $<TARGET_FILE:windhover-fw>)
  set_tests_properties(image.boot_and_close PROPERTIES LABELS "image" TIMEOUT 60)
endif()
