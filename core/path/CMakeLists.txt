# humanpt_path: clean-up of a recorded path, lines/arcs segmentation, VAL II and URScript export.
add_library(humanpt_path SHARED
  src/fit.cpp
  src/clean.cpp
  src/orientation.cpp
  src/segment.cpp
  src/programs.cpp
  src/path_io.cpp)
target_include_directories(humanpt_path PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_path PUBLIC humanpt_core humanpt_report PRIVATE nlohmann_json::nlohmann_json)
install(TARGETS humanpt_path LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_executable(test_path
    tests/test_clean.cpp
    tests/test_segment.cpp
    tests/test_programs.cpp
    tests/test_path_io.cpp)
  target_link_libraries(test_path PRIVATE humanpt_path GTest::gtest_main)
  gtest_discover_tests(test_path)
endif()

# The recorded trapezium through the real binary (a separate executable: it needs `humanpt` built).
if(HUMANPT_BUILD_TESTS)
  add_executable(test_path_recorded tests/test_recorded.cpp)
  target_link_libraries(test_path_recorded PRIVATE humanpt_path GTest::gtest_main)
  target_compile_definitions(test_path_recorded PRIVATE HUMANPT_BIN="$<TARGET_FILE:humanpt>"
    HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_path_recorded humanpt)
  gtest_discover_tests(test_path_recorded)

  # `humanpt path` with bad options, a bad states.csv and a full disk (a small tmpfs).
  add_executable(test_path_cli tests/test_path_cli.cpp)
  target_link_libraries(test_path_cli PRIVATE humanpt_path humanpt_report GTest::gtest_main)
  target_link_libraries(test_path_cli PRIVATE humanpt_test_support)
  target_compile_definitions(test_path_cli PRIVATE HUMANPT_BIN="$<TARGET_FILE:humanpt>")
  add_dependencies(test_path_cli humanpt)
  gtest_discover_tests(test_path_cli)
endif()
