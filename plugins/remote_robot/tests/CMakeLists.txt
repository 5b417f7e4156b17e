# The remote robot (ZeroMQ): schema, server guarantees and hostile input, CURVE, killed peers.
# test_remote_mock.hpp (MockRobot, ServerThread) is shared with tests/test_remote_closed_loop.cpp, so it
# includes only the public headers; test_remote_client.hpp (the client, src/) is for this folder only.
add_library(humanpt_remote_test_support INTERFACE)
target_include_directories(humanpt_remote_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(humanpt_remote_test_support INTERFACE humanpt_remote_server)

add_executable(test_remote_schema test_remote_schema.cpp)
target_link_libraries(test_remote_schema PRIVATE humanpt_remote_proto GTest::gtest_main)
gtest_discover_tests(test_remote_schema)

add_executable(test_remote_server test_remote_server.cpp test_remote_hostile.cpp test_remote_curve.cpp
  test_remote_stale.cpp)
target_include_directories(test_remote_server PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # remote_robot.hpp
target_link_libraries(test_remote_server PRIVATE humanpt_remote_test_support GTest::gtest_main)
humanpt_discover_tests(test_remote_server TIMEOUT 60)

add_executable(test_remote_client_helper test_remote_client_helper.cpp)
target_include_directories(test_remote_client_helper PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # remote_robot.hpp
target_link_libraries(test_remote_client_helper PRIVATE humanpt_remote_proto)
add_executable(test_remote_process test_remote_process.cpp)
target_include_directories(test_remote_process PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # remote_robot.hpp
target_link_libraries(test_remote_process PRIVATE humanpt_remote_test_support GTest::gtest_main)
target_compile_definitions(test_remote_process PRIVATE
  HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_remote_process humanpt test_remote_client_helper)
humanpt_discover_tests(test_remote_process TIMEOUT 60)

# The closed loop through the remote robot: the session on the simulator, directly and through the server.
add_executable(test_remote_closed_loop test_remote_closed_loop.cpp)
target_link_libraries(test_remote_closed_loop PRIVATE humanpt_test_support humanpt_session humanpt_remote_test_support GTest::gtest_main yaml-cpp)
target_compile_definitions(test_remote_closed_loop PRIVATE
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_remote_closed_loop humanpt_plugin_psvs_camera humanpt_plugin_tob_detector
  humanpt_plugin_tob_pose humanpt_plugin_sim_world humanpt_plugin_sim_robot humanpt_plugin_remote_robot
  humanpt_plugin_puma_alter alter_emulator)
humanpt_discover_tests(test_remote_closed_loop DISCOVERY_TIMEOUT 30 TIMEOUT 120)
