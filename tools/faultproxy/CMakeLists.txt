# windhover-faultproxy: seeded faults between two SocketCAN interfaces (docs/faults.md). The
# relay is tools/lib/faults; the command line is parsed apart from the sockets (tests/fuzz
# fuzzes it).
add_library(windhover_faultproxy_options STATIC options.cpp)
target_link_libraries(windhover_faultproxy_options PUBLIC windhover_cli_faults windhover_faultproxy_relay
  PRIVATE windhover_warnings)

if(TARGET windhover_hal_socketcan)
  add_executable(windhover-faultproxy main.cpp)
  target_link_libraries(windhover-faultproxy PRIVATE windhover_faultproxy_options windhover_faultproxy_relay
    windhover_canproc windhover_process_summary windhover_warnings)
endif()
