# The window's tests: Qt Test on the offscreen platform (set in the ENVIRONMENT, so scripts/test.sh and
# .ci/run need no display), and the process checks (no Qt 5, the headless contract).
set(GUI_TEST_DEFS HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUMANPT_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

add_executable(test_gui_window test_window.cpp)
target_link_libraries(test_gui_window PRIVATE humanpt_gui_lib humanpt_test_support Qt6::Test)
target_compile_definitions(test_gui_window PRIVATE ${GUI_TEST_DEFS})
add_dependencies(test_gui_window humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)
add_test(NAME gui.window COMMAND test_gui_window)
humanpt_scaled_timeout(timeout_s 300)
set_tests_properties(gui.window PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT ${timeout_s})

# The tip calibration page against `humanpt calibrate-tip`, and the path page's file dialogs.
add_executable(test_gui_tip test_tip_page.cpp)
target_link_libraries(test_gui_tip PRIVATE humanpt_gui_lib humanpt_test_support Qt6::Test)
target_compile_definitions(test_gui_tip PRIVATE ${GUI_TEST_DEFS})
add_dependencies(test_gui_tip humanpt humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)
add_test(NAME gui.tip COMMAND test_gui_tip)
humanpt_scaled_timeout(timeout_s 600)
set_tests_properties(gui.tip PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT ${timeout_s})

add_executable(test_gui_process test_process.cpp)
target_link_libraries(test_gui_process PRIVATE humanpt_gui_lib humanpt_test_support GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_compile_definitions(test_gui_process PRIVATE ${GUI_TEST_DEFS})
add_dependencies(test_gui_process humanpt humanpt-gui humanpt_plugin_puma_alter humanpt_plugin_remote_robot)
humanpt_discover_tests(test_gui_process ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT 120)

# The binaries themselves: no Qt 5 in what the loader would map for humanpt-gui or any plugin.
add_test(NAME gui.ldd_no_qt5 COMMAND sh -c
  "out=$(ldd \"$0\" \"$1\"/*.so) || exit 1; echo \"$out\" | grep -q libQt6Widgets || { echo 'ldd shows no Qt 6'; exit 1; }; if echo \"$out\" | grep libQt5; then exit 1; fi"
  $<TARGET_FILE:humanpt-gui> ${CMAKE_BINARY_DIR}/plugins)

# The robot link readout: the simulator, the ALTER emulator on a pty, the robot server process.
add_executable(test_gui_link test_link.cpp)
target_link_libraries(test_gui_link PRIVATE humanpt_gui_lib humanpt_test_support Qt6::Test GTest::gtest nlohmann_json::nlohmann_json)
target_compile_definitions(test_gui_link PRIVATE ${GUI_TEST_DEFS})
add_dependencies(test_gui_link humanpt alter_emulator humanpt_plugin_psvs_camera humanpt_plugin_tob_detector
  humanpt_plugin_tob_pose humanpt_plugin_sim_world humanpt_plugin_sim_robot humanpt_plugin_puma_alter
  humanpt_plugin_remote_robot)
add_test(NAME gui.link COMMAND test_gui_link)
humanpt_scaled_timeout(timeout_s 300)
set_tests_properties(gui.link PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT ${timeout_s})

# The calibration pages, each running the real humanpt: the Franka set (tests/data), rendered board pairs
# (the camera calibration tests' board_scenes.hpp) and psvs_render's complex images.
add_executable(test_gui_calibration test_calibration.cpp)
target_include_directories(test_gui_calibration PRIVATE ${PROJECT_SOURCE_DIR}/core/camera_calibration/tests)
target_link_libraries(test_gui_calibration PRIVATE humanpt_gui_lib humanpt_test_support humanpt_camera_calibration
  humanpt_board_render Qt6::Test GTest::gtest nlohmann_json::nlohmann_json yaml-cpp opencv_imgcodecs)
target_compile_definitions(test_gui_calibration PRIVATE ${GUI_TEST_DEFS})
add_dependencies(test_gui_calibration humanpt psvs_render humanpt_plugin_psvs_camera humanpt_plugin_tob_detector
  humanpt_plugin_tob_pose humanpt_plugin_sim_world humanpt_plugin_sim_robot)
add_test(NAME gui.calibration COMMAND test_gui_calibration)
humanpt_scaled_timeout(timeout_s 600)
set_tests_properties(gui.calibration PROPERTIES ENVIRONMENT "QT_QPA_PLATFORM=offscreen" TIMEOUT ${timeout_s})
