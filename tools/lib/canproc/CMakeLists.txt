# The two-process programs (windhover-fc, windhover-plant, windhover-canbench).

# Their drivers: when to step, publish, apply and integrate, in lockstep or in real time, on any
# hal::CanPort with an injected clock and sleep (DriverEnv): unit-tested on the in-memory bus
# with a simulated clock (tests/tools/canproc). The fc's driver does not link the plant.
add_library(windhover_canproc_core STATIC queued_port.cpp bus_errors.cpp rt_timing.cpp)
target_include_directories(windhover_canproc_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_canproc_core PUBLIC windhover_hal_api nlohmann_json::nlohmann_json
  PRIVATE windhover_warnings)

add_library(windhover_canproc_fc STATIC fc_driver.cpp)
target_link_libraries(windhover_canproc_fc PUBLIC windhover_canproc_core windhover_flight
  PRIVATE windhover_warnings)

add_library(windhover_canproc_plant STATIC plant_driver.cpp)
target_link_libraries(windhover_canproc_plant PUBLIC windhover_canproc_core windhover_runner
  PRIVATE windhover_warnings)

# The SocketCAN side: flags, receive filters, port statistics, opening the port with its log,
# the real-time set-up, and the driver environment of a real process.
if(TARGET windhover_hal_socketcan)
  add_library(windhover_canproc STATIC bus_setup.cpp socket_process.cpp)
  target_link_libraries(windhover_canproc
    PUBLIC windhover_canproc_core windhover_hal_socketcan windhover_can windhover_candump
           windhover_cli_core windhover_input_file CLI11::CLI11 nlohmann_json::nlohmann_json
    PRIVATE windhover_warnings)

  # The summaries windhover-fc, windhover-plant and windhover-faultproxy print: the one
  # translation unit of theirs that includes nlohmann/json.
  add_library(windhover_process_summary STATIC process_summary.cpp)
  target_link_libraries(windhover_process_summary
    PUBLIC windhover_canproc windhover_canproc_plant windhover_faultproxy_relay windhover_failsafe_summary
           windhover_runner
    PRIVATE nlohmann_json::nlohmann_json windhover_warnings)
  # windhover-canbench's measurement: throughput and round trips between two processes.
  add_library(windhover_canbench STATIC canbench.cpp)
  target_include_directories(windhover_canbench PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(windhover_canbench PUBLIC windhover_hal_socketcan
    PRIVATE nlohmann_json::nlohmann_json windhover_warnings)
endif()
