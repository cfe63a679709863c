find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(runner)    # lockstep scenario runner, metrics, flight summary
add_subdirectory(scenario)  # scenario files (TOML)
add_subdirectory(cli)       # the shared flying flags
add_subdirectory(io)        # file formats: candump log, CSV log, weights file
add_subdirectory(sim)       # windhover-sim
add_subdirectory(pil)       # windhover-pil: processor-in-the-loop (firmware image in QEMU)
add_subdirectory(campaign)  # campaign library and windhover-campaign
add_subdirectory(faults)    # windhover-faults: the fault campaign
add_subdirectory(train)     # windhover-train: estimator weights from recorded flights
add_subdirectory(replay)    # windhover-replay: offline trace replay through the flight task
add_subdirectory(wcet)      # windhover-wcet: worst-case timing of the flight task
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/qformat/CMakeLists.txt)
  add_subdirectory(qformat)  # windhover-qformat: prints the fixed-point format table
endif()
add_subdirectory(canproc)     # the two-process programs' drivers (and their SocketCAN side)
add_subdirectory(faultproxy)  # windhover-faultproxy: seeded faults between two interfaces
if(TARGET windhover_hal_socketcan)
  add_subdirectory(fc)        # windhover-fc: the firmware on SocketCAN
  add_subdirectory(plant)     # windhover-plant: the plant process on SocketCAN
  add_subdirectory(bench)     # windhover-canbench: SocketCAN throughput and round-trip latency
endif()
