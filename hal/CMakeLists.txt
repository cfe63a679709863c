# Interfaces the firmware sees (header-only, no OS).
add_library(windhover_hal_api INTERFACE)
target_include_directories(windhover_hal_api INTERFACE ${PROJECT_SOURCE_DIR})

# In-memory bus with a simulated clock: deterministic lockstep runs in one process.
add_library(windhover_hal_mem STATIC mem/memory_bus.cpp)  # + mem/sim_clock.hpp
target_link_libraries(windhover_hal_mem PUBLIC windhover_hal_api PRIVATE windhover_warnings)

# SocketCAN backend (Linux host only): raw AF_CAN socket on vcan0/can0.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(windhover_hal_socketcan STATIC socketcan/socketcan_port.cpp)
  target_link_libraries(windhover_hal_socketcan PUBLIC windhover_hal_api PRIVATE windhover_warnings)
endif()
