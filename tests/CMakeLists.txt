# Integration tests: the installed-style binaries as a user runs them.
add_executable(test_detect_cli test_detect_cli.cpp)
target_link_libraries(test_detect_cli PRIVATE humanpt_core GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_detect_cli PRIVATE
  HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_detect_cli humanpt psvs_render)
gtest_discover_tests(test_detect_cli)
