# humanpt_calibration: driver tip calibration (eq. 10-13, pivot LS, the live calibration of calibrate-tip
# and the window) and the replay path helpers.
add_library(humanpt_calibration SHARED
  src/tip_calibration.cpp
  src/station_collector.cpp
  src/live_tip.cpp
  src/tip_outputs.cpp
  src/path_file.cpp
  src/replay_path.cpp)
target_include_directories(humanpt_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_calibration PUBLIC humanpt_core PRIVATE humanpt_report nlohmann_json::nlohmann_json)
install(TARGETS humanpt_calibration LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_executable(test_calibration
    tests/test_tip_calibration.cpp
    tests/test_station_collector.cpp
    tests/test_live_tip.cpp
    tests/test_path_file.cpp
    tests/test_replay_path.cpp)
  target_link_libraries(test_calibration PRIVATE humanpt_calibration GTest::gtest_main yaml-cpp)
  target_link_libraries(test_calibration PRIVATE humanpt_test_support)
  gtest_discover_tests(test_calibration)
endif()

# The two commands as processes on the simulator (needs the humanpt binary and its plugins).
if(HUMANPT_BUILD_TESTS)
  add_executable(test_tip_commands tests/test_tip_commands.cpp)
  target_link_libraries(test_tip_commands PRIVATE humanpt_test_support humanpt_report GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(test_tip_commands PRIVATE
    HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_tip_commands humanpt humanpt_plugin_remote_robot humanpt_plugin_sim_robot)
  humanpt_discover_tests(test_tip_commands TIMEOUT 60)
endif()
