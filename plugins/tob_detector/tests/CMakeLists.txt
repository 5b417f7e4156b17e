add_executable(test_detector test_detector.cpp test_disc_fit.cpp)
target_link_libraries(test_detector PRIVATE humanpt_detector humanpt_scenes humanpt_psvs_render GTest::gtest_main
                      opencv_imgproc)
gtest_discover_tests(test_detector)
