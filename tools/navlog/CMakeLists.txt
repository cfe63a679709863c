# windhover-navlog: one lockstep flight on real sensors with the onboard EKF logged against the
# plant's truth, and shadow EKFs on the same sensor frames (docs/estimator.md, "On the plant's
# sensors").
add_executable(windhover-navlog main.cpp)
target_link_libraries(windhover-navlog PRIVATE windhover_runner windhover_cli CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
