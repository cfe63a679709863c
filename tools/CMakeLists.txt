find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(lib)  # the host libraries the programs share (tools/lib/README.md)

# The programs: main.cpp (wiring and the report call) and options.* (the command line, parsed
# apart from the work so that tests/fuzz fuzzes it).
add_subdirectory(sim)         # windhover-sim: one lockstep SITL flight
add_subdirectory(pil)         # windhover-pil: processor-in-the-loop (firmware image in QEMU)
add_subdirectory(campaign)    # windhover-campaign: the paper's tables
add_subdirectory(faults)      # windhover-faults: the fault campaign
add_subdirectory(train)       # windhover-train: estimator weights from recorded flights
add_subdirectory(replay)      # windhover-replay: offline trace replay through the flight task
add_subdirectory(wcet)        # windhover-wcet: worst-case timing of the flight task
add_subdirectory(qformat)     # windhover-qformat: prints the fixed-point format table
add_subdirectory(faultproxy)  # windhover-faultproxy: seeded faults between two interfaces
add_subdirectory(navlog)      # windhover-navlog: the onboard EKF against the truth on real sensors
if(TARGET windhover_hal_socketcan)
  add_subdirectory(fc)        # windhover-fc: the firmware on SocketCAN
  add_subdirectory(plant)     # windhover-plant: the plant process on SocketCAN
  add_subdirectory(bench)     # windhover-canbench: SocketCAN throughput and round-trip latency
endif()
