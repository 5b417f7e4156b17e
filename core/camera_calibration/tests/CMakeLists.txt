# Detection and calibration against the board renderer's truth (plugins/psvs_camera, test-only link).
add_executable(test_camera_calibration test_board_detection.cpp test_zhang.cpp test_real_images.cpp test_stereo.cpp)
target_link_libraries(test_camera_calibration PRIVATE humanpt_camera_calibration humanpt_board_render
  humanpt_scenes humanpt_detector opencv_imgcodecs opencv_imgproc opencv_calib3d GTest::gtest_main)
humanpt_discover_tests(test_camera_calibration TIMEOUT 240)

# The live mirror check from the TOB, against complex images rendered through a turned left camera.
add_executable(test_tob_mirror_check test_tob_mirror_check.cpp)
target_link_libraries(test_tob_mirror_check PRIVATE humanpt_camera_calibration humanpt_scenes opencv_imgproc
  GTest::gtest_main)
gtest_discover_tests(test_tob_mirror_check)

# Camera files: ViSP's own parser reads camera.xml.
add_executable(test_camera_files test_camera_files.cpp)
target_link_libraries(test_camera_files PRIVATE humanpt_camera_calibration visp_core opencv_imgcodecs GTest::gtest_main)
gtest_discover_tests(test_camera_files)

# The command as a process (needs the humanpt binary).
add_executable(test_calibrate_camera_command test_calibrate_camera_command.cpp)
target_link_libraries(test_calibrate_camera_command PRIVATE humanpt_test_support humanpt_camera_calibration humanpt_board_render
  opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(test_calibrate_camera_command PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_calibrate_camera_command humanpt)
humanpt_discover_tests(test_calibrate_camera_command TIMEOUT 180)

add_executable(test_calibrate_psvs_command test_calibrate_psvs_command.cpp)
target_link_libraries(test_calibrate_psvs_command PRIVATE humanpt_test_support humanpt_camera_calibration humanpt_board_render
  opencv_imgcodecs GTest::gtest_main)
target_compile_definitions(test_calibrate_psvs_command PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_calibrate_psvs_command humanpt)
humanpt_discover_tests(test_calibrate_psvs_command TIMEOUT 300)
