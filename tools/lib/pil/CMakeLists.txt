# Processor-in-the-loop: the plant on the host, the firmware image in QEMU, SLCAN over the
# emulated UART.
add_library(windhover_pil STATIC pil_flight.cpp realtime_flight.cpp qemu_process.cpp image_link.cpp)
target_include_directories(windhover_pil PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_pil PUBLIC windhover_runner windhover_hal_slcan windhover_image_config windhover_image_path
  PRIVATE windhover_warnings)

# Where an image is found by default, and the check that a path is one (pil, replay, wcet).
add_library(windhover_image_path STATIC image_path.cpp)
target_include_directories(windhover_image_path PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_image_path PRIVATE windhover_input_file windhover_warnings)

# What windhover-pil does after its checks: the lockstep or real-time flight, the reference
# flights, the report (nlohmann/json private to pil_report.cpp).
add_library(windhover_pil_report STATIC pil_report.cpp)
target_include_directories(windhover_pil_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_pil_report PUBLIC windhover_pil PRIVATE windhover_candump nlohmann_json::nlohmann_json
  windhover_warnings)
