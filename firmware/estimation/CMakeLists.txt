# windhover_estimation: the estimator slot (nominal, neuro, dob, rls, oracle), the three adaptive
# neural estimators, the classic baselines (disturbance observer, RLS) and their parameter models. Eigen fixed sizes only.
add_library(windhover_estimation STATIC mode.cpp estimator_bank.cpp parameter_models.cpp
  baseline_common.cpp disturbance_observer.cpp rls_estimator.cpp)
target_include_directories(windhover_estimation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_estimation PUBLIC windhover_nn windhover_math windhover_hal_api
  PRIVATE windhover_firmware_flags windhover_warnings)
