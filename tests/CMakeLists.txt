# Integration tests: the installed-style binaries as a user runs them.
add_executable(test_detect_cli test_detect_cli.cpp)
target_link_libraries(test_detect_cli PRIVATE humanpt_test_support humanpt_core GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_detect_cli PRIVATE
  HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_detect_cli humanpt psvs_render)
gtest_discover_tests(test_detect_cli)

add_executable(test_closed_loop test_closed_loop.cpp)
target_link_libraries(test_closed_loop PRIVATE humanpt_test_support humanpt_session GTest::gtest_main yaml-cpp)
target_compile_definitions(test_closed_loop PRIVATE
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_closed_loop humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)
gtest_discover_tests(test_closed_loop DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

add_executable(test_run_cli test_run_cli.cpp)
target_link_libraries(test_run_cli PRIVATE GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_run_cli PRIVATE
  HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_run_cli humanpt)
gtest_discover_tests(test_run_cli PROPERTIES TIMEOUT 120)


# Signals during run (simulator, ALTER emulator), calibrate-tip and replay, as processes.
add_executable(test_signals test_signals.cpp)
target_link_libraries(test_signals PRIVATE humanpt_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(test_signals PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_signals humanpt alter_emulator)
gtest_discover_tests(test_signals PROPERTIES TIMEOUT 180)

# Devices that cannot be opened: exit 2, named, no signal.
add_executable(test_hardware_errors test_hardware_errors.cpp)
target_link_libraries(test_hardware_errors PRIVATE humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_hardware_errors PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(test_hardware_errors humanpt humanpt_plugin_puma_alter)
gtest_discover_tests(test_hardware_errors PROPERTIES TIMEOUT 60)

# The command line: --version, did-you-mean, usage exit codes, keygen --force.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(test_cli humanpt)
gtest_discover_tests(test_cli PROPERTIES TIMEOUT 60)

# humanpt check-mirrors --config: the live mirror check from the TOB, on images rendered through a turned camera.
add_executable(test_check_mirrors_cli test_check_mirrors_cli.cpp)
target_link_libraries(test_check_mirrors_cli PRIVATE humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_check_mirrors_cli PRIVATE
  HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_check_mirrors_cli humanpt psvs_render)
gtest_discover_tests(test_check_mirrors_cli)

# humanpt run --publish: a ZeroMQ subscriber follows the cell (docs/pose_stream.md).
add_executable(test_pose_stream test_pose_stream.cpp)
target_link_libraries(test_pose_stream PRIVATE humanpt_test_support GTest::gtest_main nlohmann_json::nlohmann_json cppzmq)
target_compile_definitions(test_pose_stream PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_pose_stream humanpt)
gtest_discover_tests(test_pose_stream PROPERTIES TIMEOUT 120)

# humanpt detect on the config's image source: synthetic, video, camera errors, --frames, Ctrl-C.
add_executable(test_detect_sources test_detect_sources.cpp)
target_link_libraries(test_detect_sources PRIVATE humanpt_test_support GTest::gtest_main nlohmann_json::nlohmann_json
  opencv_videoio opencv_imgcodecs)
target_compile_definitions(test_detect_sources PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_detect_sources humanpt psvs_render)
gtest_discover_tests(test_detect_sources PROPERTIES TIMEOUT 180)

# docs/cli.md against every command's and tool's --help.
add_executable(test_cli_doc test_cli_doc.cpp)
target_link_libraries(test_cli_doc PRIVATE humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_cli_doc PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cli_doc humanpt psvs_render alter_emulator)
gtest_discover_tests(test_cli_doc PROPERTIES TIMEOUT 60)

# The README's "Using it" block in order on a temporary copy (minutes: runs every command of it).
add_executable(test_readme test_readme.cpp)
target_link_libraries(test_readme PRIVATE humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_readme PRIVATE HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  HUMANPT_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_readme humanpt psvs_render alter_emulator)
gtest_discover_tests(test_readme PROPERTIES TIMEOUT 1600)

# --log-level, --log-file, the plugins' messages, progress lines into a file.
add_executable(test_logging test_logging.cpp)
target_link_libraries(test_logging PRIVATE humanpt_test_support GTest::gtest_main opencv_videoio opencv_imgcodecs)
target_compile_definitions(test_logging PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_logging humanpt psvs_render)
gtest_discover_tests(test_logging PROPERTIES TIMEOUT 300)
