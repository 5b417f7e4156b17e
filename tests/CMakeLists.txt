# Integration tests: the installed-style binaries as a user runs them (humanpt_add_test: cmake/HumanptTest.cmake).
set(sim_plugins humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)

# humanpt detect on rendered complex images.
humanpt_add_test(test_detect_cli LIBS humanpt_test_support humanpt_core nlohmann_json::nlohmann_json
  DEPENDS humanpt psvs_render)

# The session on the simulator, in process.
humanpt_add_test(test_closed_loop LIBS humanpt_test_support humanpt_session yaml-cpp
  DEPENDS ${sim_plugins} DISCOVERY_TIMEOUT 30 TIMEOUT 300)

# humanpt run: outputs, exit codes.
humanpt_add_test(test_run_cli LIBS nlohmann_json::nlohmann_json DEPENDS humanpt TIMEOUT 120)
# Its 120 s limit reaches ctest multiplied by HUMANPT_TEST_TIMEOUT_SCALE (10 in the sanitizer builds).
math(EXPR run_cli_timeout "120 * ${HUMANPT_TEST_TIMEOUT_SCALE}")
add_test(NAME cmake.test_timeouts_scale COMMAND ${CMAKE_COMMAND} "-DTESTS_FILE=${CMAKE_CURRENT_BINARY_DIR}/test_run_cli[1]_tests.cmake"
  -DEXPECTED=${run_cli_timeout} -P ${PROJECT_SOURCE_DIR}/cmake/check_test_timeouts.cmake)

# Signals during run (simulator, ALTER emulator), calibrate-tip and replay, as processes.
humanpt_add_test(test_signals LIBS humanpt_test_support nlohmann_json::nlohmann_json
  DEPENDS humanpt alter_emulator TIMEOUT 180)

# Devices that cannot be opened: exit 2, named, no signal.
humanpt_add_test(test_hardware_errors LIBS humanpt_test_support DEPENDS humanpt humanpt_plugin_puma_alter
  TIMEOUT 60)

# The command line: --version, did-you-mean, usage exit codes, keygen --force.
humanpt_add_test(test_cli LIBS humanpt_test_support DEPENDS humanpt TIMEOUT 60)

# humanpt check-mirrors --config: the live mirror check from the TOB, on images rendered through a turned camera.
humanpt_add_test(test_check_mirrors_cli LIBS humanpt_test_support DEPENDS humanpt psvs_render)

# humanpt run --publish: a ZeroMQ subscriber follows the cell (docs/pose_stream.md).
humanpt_add_test(test_pose_stream LIBS humanpt_test_support nlohmann_json::nlohmann_json cppzmq
  DEPENDS humanpt TIMEOUT 120)

# humanpt detect on the config's image source: synthetic, video, camera errors, --frames, Ctrl-C.
humanpt_add_test(test_detect_sources LIBS humanpt_test_support nlohmann_json::nlohmann_json
  opencv_videoio opencv_imgcodecs DEPENDS humanpt psvs_render TIMEOUT 180)

# docs/cli.md against every command's and tool's --help.
humanpt_add_test(test_cli_doc LIBS humanpt_test_support DEPENDS humanpt psvs_render alter_emulator TIMEOUT 60)

# The README's "Using it" block in order on a temporary copy (minutes: runs every command of it).
humanpt_add_test(test_readme LIBS humanpt_test_support DEPENDS humanpt psvs_render alter_emulator TIMEOUT 1600)

# --log-level, --log-file, the plugins' messages, progress lines into a file.
humanpt_add_test(test_logging LIBS humanpt_test_support opencv_videoio opencv_imgcodecs
  DEPENDS humanpt psvs_render TIMEOUT 300)

# psvs_render --board: board pairs through the PSVS's virtual cameras, then calibrate-psvs on the files.
humanpt_add_test(test_render_boards LIBS humanpt_test_support nlohmann_json::nlohmann_json DEPENDS humanpt psvs_render)
