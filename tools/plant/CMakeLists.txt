add_executable(windhover-plant main.cpp)
target_link_libraries(windhover-plant PRIVATE windhover_canproc windhover_runner windhover_sitl
  windhover_warnings)
