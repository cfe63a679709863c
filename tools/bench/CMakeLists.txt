add_executable(windhover-canbench main.cpp)
target_link_libraries(windhover-canbench PRIVATE windhover_hal_socketcan CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
