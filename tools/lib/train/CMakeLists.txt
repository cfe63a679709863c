# Host-side training of the estimator networks from recorded flights, and the lockstep flight
# with access to its flight task (windhover-sim --weights / --save-weights).
add_library(windhover_train STATIC recorded_flight.cpp training_set.cpp)
target_include_directories(windhover_train PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_train PUBLIC windhover_runner windhover_weights
  PRIVATE windhover_input_file windhover_warnings)
