# windhover-campaign's command line, apart from the campaign (tests/fuzz fuzzes it).
add_library(windhover_campaign_options STATIC options.cpp)
target_link_libraries(windhover_campaign_options PUBLIC windhover_cli PRIVATE windhover_campaign windhover_warnings)

add_executable(windhover-campaign main.cpp)
target_link_libraries(windhover-campaign PRIVATE windhover_campaign_options windhover_campaign windhover_cli CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
