# windhover-sim's command line, apart from the flight (tests/fuzz fuzzes it).
add_library(windhover_sim_options STATIC options.cpp)
target_link_libraries(windhover_sim_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-sim main.cpp)
target_link_libraries(windhover-sim PRIVATE windhover_sim_options windhover_runner windhover_cli windhover_csv_log windhover_candump windhover_weights windhover_train windhover_trace_header CLI11::CLI11 nlohmann_json::nlohmann_json
  windhover_warnings)
