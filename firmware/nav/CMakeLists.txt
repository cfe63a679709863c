# windhover_nav: the onboard state estimator (error-state EKF on a delayed horizon,
# docs/estimator.md). Plain fixed arrays, no Eigen; no heap, no exceptions.
add_library(windhover_nav STATIC ekf.cpp)
target_link_libraries(windhover_nav
  PUBLIC windhover_math
  PRIVATE windhover_firmware_flags windhover_warnings)
