# windhover-pil: the plant on the host, the firmware image in QEMU, SLCAN over the emulated UART.
add_library(windhover_pil STATIC pil_flight.cpp qemu_process.cpp image_link.cpp)
target_include_directories(windhover_pil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_pil PUBLIC windhover_runner windhover_hal_slcan windhover_image_config
  PRIVATE windhover_warnings)

# windhover-pil's command line, apart from the flight (tests/fuzz fuzzes it).
add_library(windhover_pil_options STATIC options.cpp)
target_link_libraries(windhover_pil_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-pil main.cpp)
target_link_libraries(windhover-pil PRIVATE windhover_pil_options windhover_pil windhover_cli windhover_runner
  windhover_candump CLI11::CLI11 nlohmann_json::nlohmann_json windhover_warnings)
# The image the default build of the cortex-m7 preset writes (--image overrides it).
target_compile_definitions(windhover-pil PRIVATE
  WINDHOVER_DEFAULT_IMAGE="${PROJECT_SOURCE_DIR}/build-cortex-m7/bin/windhover-fw.elf")
