# windhover-plant's command line, apart from the bus (tests/fuzz fuzzes it).
add_library(windhover_plant_options STATIC options.cpp)
target_link_libraries(windhover_plant_options PUBLIC windhover_cli windhover_canproc PRIVATE windhover_warnings)

add_executable(windhover-plant main.cpp)
target_link_libraries(windhover-plant PRIVATE windhover_plant_options windhover_canproc windhover_canproc_plant
  windhover_runner windhover_cli windhover_process_summary windhover_warnings)
