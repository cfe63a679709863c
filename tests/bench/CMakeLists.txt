# Benchmarks (not CTest tests): run by hand, numbers quoted in docs/ with the command.
find_package(benchmark REQUIRED)
add_executable(windhover_estimator_bench bench_estimators.cpp)
target_link_libraries(windhover_estimator_bench PRIVATE windhover_estimation benchmark::benchmark
  windhover_warnings)

# windhover's LM against cminpack's lmder and Eigen's unsupported LevenbergMarquardt.
find_package(PkgConfig REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(CMINPACK REQUIRED IMPORTED_TARGET cminpack)
add_executable(windhover_peer_bench bench_peers.cpp)
target_link_libraries(windhover_peer_bench PRIVATE windhover_estimation PkgConfig::CMINPACK
  nlohmann_json::nlohmann_json)

# Offline replay speed of windhover-replay (ticks/s, 15 s trace, nominal and neuro).
add_executable(windhover_replay_bench bench_replay.cpp)
target_link_libraries(windhover_replay_bench PRIVATE windhover_replay benchmark::benchmark
  windhover_warnings)

# Micro-benchmarks of the estimators' kernels and their growth with hidden size, window and
# data set (docs/timing.md; tools/scripts/wcet/growth.sh makes the table and plot).
add_executable(windhover_growth_bench bench_growth.cpp)
target_link_libraries(windhover_growth_bench PRIVATE windhover_nn benchmark::benchmark windhover_warnings)
