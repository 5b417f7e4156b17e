# Test plugins, built as real shared libraries into their own folder.
set(TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
add_library(test_plugin_mock MODULE plugins/mock_plugin.cpp)
set_target_properties(test_plugin_mock PROPERTIES PREFIX "" OUTPUT_NAME humanpt_mock
  LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
target_link_libraries(test_plugin_mock PRIVATE humanpt_core)
set(broken_names "" no_entry bad_version bad_size no_components null_factory)
foreach(kind 1 2 3 4 5)
  list(GET broken_names ${kind} bname)
  add_library(test_plugin_${bname} MODULE plugins/broken_plugins.cpp)
  target_compile_definitions(test_plugin_${bname} PRIVATE BROKEN_KIND=${kind})
  set_target_properties(test_plugin_${bname} PROPERTIES PREFIX "" OUTPUT_NAME humanpt_${bname}
    LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR} CXX_VISIBILITY_PRESET hidden)
  target_link_libraries(test_plugin_${bname} PRIVATE humanpt_core)
  list(APPEND broken_targets test_plugin_${bname})
endforeach()
# Truncated copies of the real mock plugin (half of it, and only its first 200 bytes: the ELF header and
# part of the program headers), made after every build of the mock.
add_custom_command(TARGET test_plugin_mock POST_BUILD
  COMMAND ${CMAKE_COMMAND} -DIN=$<TARGET_FILE:test_plugin_mock> -DOUT=${TEST_PLUGIN_DIR}/humanpt_truncated_half.so
          -DKEEP=half -P ${CMAKE_CURRENT_SOURCE_DIR}/truncate_plugin.cmake
  COMMAND ${CMAKE_COMMAND} -DIN=$<TARGET_FILE:test_plugin_mock> -DOUT=${TEST_PLUGIN_DIR}/humanpt_truncated_head.so
          -DKEEP=200 -P ${CMAKE_CURRENT_SOURCE_DIR}/truncate_plugin.cmake
  VERBATIM)
# A file that is not a library at all.
file(WRITE ${TEST_PLUGIN_DIR}/humanpt_not_a_library.so "this is text, not an ELF file\n")

add_executable(test_core test_config.cpp test_geometry.cpp test_plugin_loader.cpp test_tob_layout.cpp
  test_numbers.cpp test_atomic_file.cpp)
target_link_libraries(test_core PRIVATE humanpt_core GTest::gtest_main)
target_compile_definitions(test_core PRIVATE TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}")
target_link_libraries(test_core PRIVATE humanpt_test_support)
add_dependencies(test_core test_plugin_mock ${broken_targets})
gtest_discover_tests(test_core)

add_executable(test_psvs_model test_psvs_model.cpp)
target_link_libraries(test_psvs_model PRIVATE humanpt_psvs_model GTest::gtest_main opencv_calib3d)
gtest_discover_tests(test_psvs_model)

add_executable(test_servo test_servo.cpp)
target_link_libraries(test_servo PRIVATE humanpt_servo GTest::gtest_main)
gtest_discover_tests(test_servo)
