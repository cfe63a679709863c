# windhover-navlog's flight (the onboard EKF against the plant's truth, the shadow EKFs, the
# per-tick CSV) and its report (nlohmann/json private to navlog_report.cpp).
add_library(windhover_navlog STATIC navlog_flight.cpp navlog_report.cpp)
target_include_directories(windhover_navlog PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(windhover_navlog PUBLIC windhover_runner PRIVATE nlohmann_json::nlohmann_json windhover_warnings)
