# Target-independent flight code. Depends on Eigen (fixed sizes) and the HAL interfaces only;
# built without exceptions or RTTI.
add_subdirectory(math)        # windhover_math: guarded ops, saturating conversions, Q formats
add_subdirectory(can)         # windhover_can: the one CAN frame codec (firmware and plant)
add_subdirectory(control)     # windhover_control: PID, position/attitude controllers, mixer
add_subdirectory(trajectory)  # windhover_trajectory: reference trajectories (25)-(30)
add_subdirectory(nn)          # windhover_nn: fixed-size MLP, Levenberg-Marquardt trainers
add_subdirectory(estimation)  # windhover_estimation: estimator slot, the three neural estimators
add_subdirectory(nav)         # windhover_nav: the onboard state estimator (error-state EKF)
add_subdirectory(safety)      # windhover_safety: failsafe state machine, tick guard (late/missing data)
add_subdirectory(app)         # windhover_flight: the flight task wiring algorithms to ports
add_subdirectory(image)       # the bare-metal images' composition roots (and windhover_image_config)
