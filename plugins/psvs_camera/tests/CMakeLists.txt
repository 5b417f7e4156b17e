add_executable(test_renderer test_renderer.cpp test_renderer_noise.cpp test_pose_bound.cpp)
target_link_libraries(test_renderer PRIVATE humanpt_psvs_render opencv_imgproc GTest::gtest_main)
gtest_discover_tests(test_renderer)

# Loads the plugin module as a real .so from the build tree, besides testing the sources directly.
add_executable(test_image_sources test_image_sources.cpp)
target_link_libraries(test_image_sources PRIVATE humanpt_psvs_sources opencv_imgcodecs opencv_videoio
                      GTest::gtest_main)
target_compile_definitions(test_image_sources PRIVATE HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_image_sources humanpt_plugin_psvs_camera)
gtest_discover_tests(test_image_sources)
