# windhover-wcet's command line, apart from the timing (tests/fuzz fuzzes it).
add_library(windhover_wcet_options STATIC options.cpp)
target_include_directories(windhover_wcet_options PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_wcet_options PUBLIC windhover_cli PRIVATE windhover_warnings)

add_executable(windhover-wcet main.cpp)
target_link_libraries(windhover-wcet PRIVATE windhover_wcet_options windhover_wcet windhover_warnings)
