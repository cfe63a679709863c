# The host libraries, one folder per purpose, in dependency order. Each is one or more CMake
# targets; the programs in tools/<program>/ link them. What may include what: tests/house.
add_subdirectory(scenario)  # what a flight is (Scenario) and scenario files (TOML)
add_subdirectory(runner)    # the lockstep runner, the plant rig, metrics, the flight summary
add_subdirectory(cli)       # command-line checks and the shared flying flags
add_subdirectory(io)        # file formats: candump log, CSV log, weights file
add_subdirectory(train)     # training from recorded flights
add_subdirectory(campaign)  # experiments × estimators × seeds, the paper's tables
add_subdirectory(replay)    # trace replay through the flight task (host and image targets)
add_subdirectory(pil)       # the firmware image in QEMU against the host plant
add_subdirectory(navlog)    # the onboard EKF against the plant's truth, shadow EKFs (windhover-navlog)
add_subdirectory(timing)    # worst-case timing streams, host timing, the image target
add_subdirectory(canproc)   # the two-process programs' drivers and their SocketCAN side
add_subdirectory(faults)    # the fault relay of windhover-faultproxy
add_subdirectory(report)    # reports: the fixed-point table, generated document blocks
