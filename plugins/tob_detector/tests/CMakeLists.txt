add_executable(test_detector test_detector.cpp test_disc_fit.cpp test_bright_clutter.cpp test_real_footage.cpp
                             test_misaligned_mirror.cpp test_tuning.cpp)
target_link_libraries(test_detector PRIVATE humanpt_detector humanpt_scenes humanpt_psvs_render GTest::gtest_main
                      opencv_imgproc opencv_imgcodecs opencv_features2d opencv_calib3d)
# Real footage from the Debian package visp-images-data (scripts/deps.sh); the test says SKIPPED without it.
# Its references come from OpenCV (features2d: SimpleBlobDetector; calib3d: findCirclesGrid).
set(HUMANPT_VISP_IMAGES_DIR "/usr/share/visp-images-data/ViSP-images" CACHE PATH "ViSP-images folder (visp-images-data)")
target_compile_definitions(test_detector PRIVATE HUMANPT_VISP_IMAGES_DIR="${HUMANPT_VISP_IMAGES_DIR}")
gtest_discover_tests(test_detector)
