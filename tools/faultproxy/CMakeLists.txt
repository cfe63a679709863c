# windhover-faultproxy: seeded faults between two SocketCAN interfaces (docs/faults.md).
# The relay runs on any hal::CanPort (unit-tested on the in-memory bus, tests/unit); the command
# line is parsed apart from the sockets (tests/fuzz fuzzes it).
add_library(windhover_faultproxy_relay STATIC relay.cpp)
target_include_directories(windhover_faultproxy_relay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_faultproxy_relay PUBLIC windhover_faults windhover_hal_api windhover_can
  windhover_failsafe_summary nlohmann_json::nlohmann_json PRIVATE windhover_warnings)

add_library(windhover_faultproxy_options STATIC options.cpp)
target_link_libraries(windhover_faultproxy_options PUBLIC windhover_cli_faults windhover_faultproxy_relay
  PRIVATE windhover_warnings)

if(TARGET windhover_hal_socketcan)
  add_executable(windhover-faultproxy main.cpp)
  target_link_libraries(windhover-faultproxy PRIVATE windhover_faultproxy_options windhover_faultproxy_relay
    windhover_canproc windhover_warnings)
endif()
