# The relay of windhover-faultproxy: every frame between two ports through the seeded fault
# layer; it runs on any hal::CanPort (unit-tested on the in-memory bus, tests/tools/canproc).
add_library(windhover_faultproxy_relay STATIC relay.cpp)
target_include_directories(windhover_faultproxy_relay PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_faultproxy_relay PUBLIC windhover_faults windhover_hal_api windhover_can
  windhover_failsafe_summary nlohmann_json::nlohmann_json PRIVATE windhover_warnings)

# The fault campaign of windhover-faults.
add_library(windhover_fault_campaign STATIC fault_campaign.cpp)
target_include_directories(windhover_fault_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_fault_campaign PUBLIC windhover_runner windhover_cli
  PRIVATE nlohmann_json::nlohmann_json windhover_warnings)
