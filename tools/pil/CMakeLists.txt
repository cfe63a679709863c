# windhover-pil's command line, apart from the flight (tests/fuzz fuzzes it).
add_library(windhover_pil_options STATIC options.cpp)
target_link_libraries(windhover_pil_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-pil main.cpp)
target_link_libraries(windhover-pil PRIVATE windhover_pil_options windhover_pil_report windhover_image_path
  windhover_input_file windhover_candump windhover_warnings)
