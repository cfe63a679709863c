# File formats of the host tools.

# candump log reader/writer (can-utils format) and the bus-to-candump trace writer.
add_library(windhover_candump STATIC candump_log.cpp)  # + trace_writer.hpp
target_include_directories(windhover_candump PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_candump PUBLIC windhover_hal_api PRIVATE windhover_warnings)

# The per-tick CSV of a lockstep flight (windhover-sim --csv; read back by windhover-train).
add_library(windhover_csv_log STATIC csv_log.cpp)
target_include_directories(windhover_csv_log PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_csv_log PUBLIC windhover_runner PRIVATE windhover_warnings)

# Estimator weights file (windhover-train, windhover-sim --weights / --save-weights, windhover-fc).
add_library(windhover_weights STATIC weights_file.cpp)
target_include_directories(windhover_weights PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_weights PUBLIC windhover_estimation nlohmann_json::nlohmann_json
  PRIVATE windhover_input_file windhover_warnings)

# The scenario header of a trace (windhover-sim --trace writes it, windhover-replay reads it).
add_library(windhover_trace_header STATIC trace_header.cpp)
target_include_directories(windhover_trace_header PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_trace_header PUBLIC windhover_scenario windhover_cli PRIVATE windhover_warnings)

# The reader of every input file: regular files only, a size limit per kind, the TOML nesting
# check (docs/cli.md, "Input files").
add_library(windhover_input_file STATIC input_file.cpp)
target_include_directories(windhover_input_file PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_input_file PRIVATE windhover_warnings)
