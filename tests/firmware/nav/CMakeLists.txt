# firmware/nav: the onboard EKF against a seeded truth (unit tier).
windhover_test(windhover_nav_tests
  SOURCES test_ekf.cpp
  LIBS windhover_nav Eigen3::Eigen
  LABELS unit)

# The stages' host instruction counts under callgrind (nav_cost.sh; not a test).
add_executable(windhover_nav_cost nav_cost.cpp)
target_link_libraries(windhover_nav_cost PRIVATE windhover_nav Eigen3::Eigen windhover_warnings)
