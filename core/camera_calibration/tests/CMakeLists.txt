# Detection and calibration against the board renderer's truth (plugins/psvs_camera, test-only link).
add_executable(test_camera_calibration test_board_detection.cpp test_zhang.cpp)
target_link_libraries(test_camera_calibration PRIVATE humanpt_camera_calibration humanpt_board_render
  opencv_imgcodecs GTest::gtest_main)
gtest_discover_tests(test_camera_calibration PROPERTIES TIMEOUT 120)
