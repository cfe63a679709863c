# The campaign library (experiments from scenario files, cases, statistics, the paper's
# tables), its case files and summary writers, and windhover-campaign.
add_library(windhover_campaign STATIC campaign.cpp case_store.cpp summary_writer.cpp)  # + paper_tables.hpp
target_include_directories(windhover_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_campaign PUBLIC windhover_runner windhover_scenario_file
  nlohmann_json::nlohmann_json PRIVATE windhover_warnings)
# The paper's scenario files (the campaign's built-in grid) in the source tree.
set_property(SOURCE campaign.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# windhover-campaign's command line, apart from the campaign (tests/fuzz fuzzes it).
add_library(windhover_campaign_options STATIC options.cpp)
target_link_libraries(windhover_campaign_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-campaign main.cpp)
target_link_libraries(windhover-campaign PRIVATE windhover_campaign_options windhover_campaign windhover_cli CLI11::CLI11
  nlohmann_json::nlohmann_json windhover_warnings)
