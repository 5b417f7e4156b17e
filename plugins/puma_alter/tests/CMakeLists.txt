add_executable(test_alter_protocol test_alter_protocol.cpp)
target_include_directories(test_alter_protocol PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # alter_robot.hpp
target_link_libraries(test_alter_protocol PRIVATE humanpt_alter_robot_lib GTest::gtest_main)
gtest_discover_tests(test_alter_protocol)

# The link against the emulator on a pty, and the circle experiment through it.
add_executable(test_alter_link test_alter_link.cpp)
target_include_directories(test_alter_link PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # alter_robot.hpp
target_link_libraries(test_alter_link PRIVATE humanpt_test_support humanpt_alter_robot_lib GTest::gtest_main yaml-cpp)
target_compile_definitions(test_alter_link PRIVATE
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}"
  HUMANPT_EMULATOR="$<TARGET_FILE:alter_emulator>")
add_dependencies(test_alter_link alter_emulator humanpt_plugin_puma_alter humanpt_plugin_psvs_camera
  humanpt_plugin_tob_detector humanpt_plugin_tob_pose humanpt_plugin_sim_world humanpt_plugin_sim_robot)
humanpt_discover_tests(test_alter_link DISCOVERY_TIMEOUT 30 TIMEOUT 120)

add_executable(test_alter_circle test_alter_circle.cpp)
target_link_libraries(test_alter_circle PRIVATE humanpt_test_support humanpt_session GTest::gtest_main yaml-cpp)
target_compile_definitions(test_alter_circle PRIVATE
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}"
  HUMANPT_EMULATOR="$<TARGET_FILE:alter_emulator>")
add_dependencies(test_alter_circle alter_emulator humanpt_plugin_puma_alter humanpt_plugin_psvs_camera
  humanpt_plugin_tob_detector humanpt_plugin_tob_pose humanpt_plugin_sim_world humanpt_plugin_sim_robot)
humanpt_discover_tests(test_alter_circle DISCOVERY_TIMEOUT 30 TIMEOUT 120)
