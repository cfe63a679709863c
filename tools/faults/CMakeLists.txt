add_executable(windhover-faults main.cpp)
target_link_libraries(windhover-faults PRIVATE windhover_runner windhover_cli CLI11::CLI11 nlohmann_json::nlohmann_json
  windhover_warnings)
