# Shared by the two-process programs (windhover-fc, windhover-plant, windhover-canbench):
# flags, receive filters, the queued port, absolute-time loops and their lateness statistics.
add_library(windhover_canproc STATIC bus_setup.cpp queued_port.cpp rt_timing.cpp)
target_include_directories(windhover_canproc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_canproc
  PUBLIC windhover_hal_socketcan windhover_can CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE windhover_warnings)
