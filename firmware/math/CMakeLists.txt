add_library(windhover_math INTERFACE)
target_include_directories(windhover_math INTERFACE ${PROJECT_SOURCE_DIR})
