# Reports that programs print: the fixed-point table (windhover-qformat) and generated blocks
# inside hand-written documents.
add_library(windhover_report STATIC qformat_table.cpp marked_block.cpp)
target_include_directories(windhover_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_report PRIVATE windhover_input_file windhover_math windhover_warnings)
