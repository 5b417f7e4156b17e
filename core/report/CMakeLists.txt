# humanpt_report: recording, error statistics, comparison with the paper's tables, plots.
add_library(humanpt_report SHARED
  src/recorder.cpp
  src/csv_sidecar.cpp
  src/error_stats.cpp
  src/paper_tables.cpp
  src/report.cpp
  src/plot.cpp
  src/png_file.cpp
  src/figures.cpp
  src/recording.cpp)
target_include_directories(humanpt_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_report PUBLIC humanpt_core
  PRIVATE opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json)
install(TARGETS humanpt_report LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_executable(test_report
    tests/test_recorder.cpp
    tests/test_error_stats.cpp
    tests/test_paper_tables.cpp
    tests/test_report_json.cpp
    tests/test_plot.cpp)
  target_link_libraries(test_report PRIVATE humanpt_report opencv_imgcodecs nlohmann_json::nlohmann_json
    GTest::gtest_main)
  target_link_libraries(test_report PRIVATE humanpt_test_support)
  gtest_discover_tests(test_report)
endif()
