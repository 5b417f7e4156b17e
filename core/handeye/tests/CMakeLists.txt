# The solver against simulated truth (corner noise, and boards rendered and detected); the pose files; the
# command as a process.
add_executable(test_handeye test_solver.cpp test_rendered.cpp test_pose_files.cpp test_real_data.cpp test_intrinsics.cpp)
target_link_libraries(test_handeye PRIVATE humanpt_handeye humanpt_cell_calibration humanpt_board_render opencv_calib3d
  GTest::gtest_main)
target_compile_definitions(test_handeye PRIVATE HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
humanpt_discover_tests(test_handeye TIMEOUT 300)

add_executable(test_calibrate_handeye_command test_calibrate_handeye_command.cpp)
target_link_libraries(test_calibrate_handeye_command PRIVATE humanpt_test_support humanpt_handeye humanpt_camera_calibration
  humanpt_board_render opencv_imgcodecs nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(test_calibrate_handeye_command PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_calibrate_handeye_command humanpt humanpt_plugin_psvs_camera humanpt_plugin_tob_detector
  humanpt_plugin_tob_pose humanpt_plugin_sim_world humanpt_plugin_sim_robot humanpt_plugin_puma_alter alter_emulator)
humanpt_discover_tests(test_calibrate_handeye_command TIMEOUT 300)
