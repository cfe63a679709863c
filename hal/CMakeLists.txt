# Interfaces the firmware sees (header-only, no OS).
add_library(windhover_hal_api INTERFACE)
target_include_directories(windhover_hal_api INTERFACE ${PROJECT_SOURCE_DIR})

# Lawicel SLCAN: CAN frames as text lines over a serial link (the board's UART, the PIL host).
add_library(windhover_hal_slcan STATIC slcan/slcan_codec.cpp slcan/slcan_port.cpp)
target_link_libraries(windhover_hal_slcan PUBLIC windhover_hal_api
  PRIVATE windhover_firmware_flags windhover_warnings)
# UBSan's vptr check (part of -fsanitize=undefined) in code built with RTTI looks up the typeinfo
# of SlcanPort, which this -fno-rtti library does not emit (undefined reference at link time):
# its users go without that one check in sanitizer builds.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*undefined")
  target_compile_options(windhover_hal_slcan INTERFACE -fno-sanitize=vptr)
endif()

if(WINDHOVER_FIRMWARE_ONLY)
  return()  # the host backends below need the OS
endif()

# In-memory bus with a simulated clock: deterministic lockstep runs in one process.
add_library(windhover_hal_mem STATIC mem/memory_bus.cpp)  # + mem/sim_clock.hpp
target_link_libraries(windhover_hal_mem PUBLIC windhover_hal_api PRIVATE windhover_warnings)

# SocketCAN backend (Linux host only): raw AF_CAN socket on vcan0/can0.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux")
  add_library(windhover_hal_socketcan STATIC socketcan/socketcan_port.cpp)
  target_link_libraries(windhover_hal_socketcan PUBLIC windhover_hal_api PRIVATE windhover_warnings)
endif()
