# windhover-faults' command line, apart from the campaign (tests/fuzz fuzzes it).
add_library(windhover_faults_options STATIC options.cpp)
target_link_libraries(windhover_faults_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-faults main.cpp)
target_link_libraries(windhover-faults PRIVATE windhover_faults_options windhover_fault_campaign nlohmann_json::nlohmann_json
  windhover_warnings)
