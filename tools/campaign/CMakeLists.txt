add_executable(windhover-campaign main.cpp)
target_link_libraries(windhover-campaign PRIVATE windhover_runner CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
