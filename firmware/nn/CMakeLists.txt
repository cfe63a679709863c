# windhover_nn: header-only fixed-size MLP (mlp.hpp) and in-place Levenberg-Marquardt trainers
# (window_trainer.hpp, batch_trainer.hpp; their settings and schedule in lm_config.hpp).
add_library(windhover_nn INTERFACE)
target_include_directories(windhover_nn INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_nn INTERFACE Eigen3::Eigen windhover_math)
