add_executable(test_puma_kinematics test_puma_kinematics.cpp)
target_link_libraries(test_puma_kinematics PRIVATE humanpt_puma_kinematics GTest::gtest_main)
gtest_discover_tests(test_puma_kinematics)

# SimRobot from the static library, and the plugin module loaded as a real .so from the build tree.
add_executable(test_sim_robot test_sim_robot.cpp test_sim_robot_config.cpp)
target_include_directories(test_sim_robot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)  # ode_arm.hpp
target_link_libraries(test_sim_robot PRIVATE humanpt_sim_robot_lib GTest::gtest_main)
target_compile_definitions(test_sim_robot PRIVATE HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_sim_robot humanpt_plugin_sim_robot)
gtest_discover_tests(test_sim_robot)

# The replay's dry run through the PUMA's ArmKinematics.
add_executable(test_puma_arm test_puma_arm.cpp)
target_link_libraries(test_puma_arm PRIVATE humanpt_test_support humanpt_puma_kinematics humanpt_calibration GTest::gtest_main)
gtest_discover_tests(test_puma_arm)
