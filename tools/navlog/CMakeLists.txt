# windhover-navlog: one lockstep flight on real sensors with the onboard EKF logged against the
# plant's truth, and shadow EKFs on the same sensor frames (docs/estimator.md, "On the plant's
# sensors"). The flight and the report are tools/lib/navlog/.
add_library(windhover_navlog_options STATIC options.cpp)
target_link_libraries(windhover_navlog_options PUBLIC windhover_cli windhover_navlog PRIVATE windhover_warnings)

add_executable(windhover-navlog main.cpp)
target_link_libraries(windhover-navlog PRIVATE windhover_navlog_options windhover_navlog windhover_warnings)
