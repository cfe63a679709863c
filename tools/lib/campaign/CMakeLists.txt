# The campaign library (experiments from scenario files, cases, statistics, the paper's
# tables), its case files and summary writers.
add_library(windhover_campaign STATIC campaign.cpp campaign_run.cpp case_store.cpp summary_writer.cpp)  # + paper_tables.hpp
target_include_directories(windhover_campaign PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_campaign PUBLIC windhover_runner windhover_scenario_file
  nlohmann_json::nlohmann_json PRIVATE windhover_input_file windhover_warnings)
# The paper's scenario files (the campaign's built-in grid) in the source tree.
set_property(SOURCE campaign.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  WINDHOVER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
