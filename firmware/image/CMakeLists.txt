# The composition roots of the bare-metal images: the flight image, its start-up configuration,
# the timing image and the board probes. They wire firmware/ to the board runtime (hal/board);
# nothing else includes them.

# The flight image's start-up configuration (parsed by the image, written by windhover-pil):
# pure code, built on the host too.
add_library(windhover_image_config STATIC image_config.cpp)
target_link_libraries(windhover_image_config PUBLIC windhover_flight
  PRIVATE windhover_firmware_flags windhover_warnings)

if(NOT WINDHOVER_FIRMWARE_ONLY)
  return()  # the images below need the board runtime (hal/board, firmware-only builds)
endif()

set(WINDHOVER_BOARD "mps2-an500" CACHE STRING "QEMU board the image is for: mps2-an500 or mps2-an386")
# The offline training's rank update goes through Eigen's blocked product, which puts its
# ~95 KiB blocking workspace on the stack (docs/cortex-m.md); the board reserves 128 KiB.
set(WINDHOVER_STACK_BUDGET 102400)  # largest stack one control tick may use [bytes]
find_program(WINDHOVER_QEMU qemu-system-arm)

# The flight image.
add_executable(windhover-fw flight_image.cpp tick_stamp_port.cpp)
set_target_properties(windhover-fw PROPERTIES SUFFIX ".elf")
target_link_libraries(windhover-fw PRIVATE windhover_image_config windhover_flight
  windhover_board_mps2 windhover_firmware_flags windhover_warnings)

# Negative control of the heap proof: calls new and keeps the pointer. It must fail to link
# (the link proof test builds it and checks why); never part of the default build.
add_executable(windhover-heap-control EXCLUDE_FROM_ALL heap_control.cpp)
set_target_properties(windhover-heap-control PROPERTIES SUFFIX ".elf")
target_link_libraries(windhover-heap-control PRIVATE windhover_board_mps2 windhover_firmware_flags)

# Sizes, worst stack depth of one tick (budget enforced), and the heap proof.
add_custom_command(TARGET windhover-fw POST_BUILD
  COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/cmake/image_report.py
          --image $<TARGET_FILE:windhover-fw> --size ${CMAKE_SIZE} --nm ${CMAKE_NM}
          --objdump ${CMAKE_OBJDUMP}
          --objects ${PROJECT_BINARY_DIR}
          # The other programs' own objects (each has its own app_main).
          --exclude-objects "windhover-wcet-image[.]dir|windhover-libm-probe[.]dir|windhover-heap-control[.]dir"
          --root _ZN9windhover3app10FlightTask4stepEv
          --entry board_start --isr systick_handler --isr uart0_rx_handler
          --budget ${WINDHOVER_STACK_BUDGET}
          # The image's CanPort is the tick-stamping port around the SLCAN port; its
          # SerialLink the UART. The stage probe (timing builds) is not set in the flight
          # image. The start-up's call through .init_array has no target (the image has no
          # static constructors; checked).
          --indirect "FlightTask|EstimatorBank|app_main=_ZN9windhover(3hal9SlcanPort|5board13TickStampPort)(4send|7receive)E"
          --indirect "SlcanPort|app_main=_ZN9windhover5board4Uart(9read_byte|5write)E"
          --indirect "board_start=-"
          # The navigation's only indirect calls are its stage probe's (timing builds), never
          # set here.
          --indirect "nav3Ekf|app8NavInput=-"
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
  # Timer mode without a plant (docs/timing.md, "Pre-emptible learning"): the SysTick runs the
  # control part, the main loop the learning on its own stack; 200 ticks counted, then a close.
  add_test(NAME image.timer_mode
    COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/cmake/timer_mode_test.py ${WINDHOVER_QEMU}
            ${WINDHOVER_BOARD} $<TARGET_FILE:windhover-fw>)
  set_tests_properties(image.timer_mode PROPERTIES LABELS "image" TIMEOUT 120)
endif()

# windhover-wcet-image: the flight task (windhover_flight, as in the flight image) timed on the
# Cortex-M7 in QEMU by windhover-wcet --target cortex-m7, on the board runtime (hal/board/mps2:
# start-up, FPGAIO counter, semihosting files). Cortex-M7 board only: the host tool runs it on
# mps2-an500.
if(WINDHOVER_BOARD STREQUAL "mps2-an500")
  add_executable(windhover-wcet-image wcet_image.cpp)
  set_target_properties(windhover-wcet-image PROPERTIES SUFFIX ".elf")
  target_link_libraries(windhover-wcet-image PRIVATE windhover_image_config windhover_flight windhover_board_mps2
    windhover_firmware_flags windhover_warnings)
  # The image's libm against the host's, bit for bit (tools/scripts/wcet/libm_compare.py).
  add_executable(windhover-libm-probe libm_probe.cpp)
  set_target_properties(windhover-libm-probe PROPERTIES SUFFIX ".elf")
  target_link_libraries(windhover-libm-probe PRIVATE windhover_board_mps2 windhover_firmware_flags
    windhover_warnings)
endif()
