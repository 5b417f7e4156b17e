# humanpt: the thin host (CLI parsing and printing). It links only core libraries (the loop is
# core/session); every role comes from a plugin named in the config.
add_executable(humanpt humanpt/main.cpp humanpt/detect_command.cpp humanpt/run_command.cpp
  humanpt/robot_server_command.cpp humanpt/keygen_command.cpp humanpt/path_command.cpp
  humanpt/calibrate_command.cpp humanpt/replay_command.cpp humanpt/session_print.cpp humanpt/pose_stream.cpp)
target_link_libraries(humanpt PRIVATE humanpt_session humanpt_path humanpt_calibration humanpt_remote_server cppzmq CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(humanpt PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
# --version: the project version and the git revision the build was configured from.
execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  OUTPUT_VARIABLE HUMANPT_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE git_rc)
if(NOT git_rc EQUAL 0 OR HUMANPT_GIT_REVISION STREQUAL "")
  set(HUMANPT_GIT_REVISION "unknown")
endif()
target_compile_definitions(humanpt PRIVATE HUMANPT_VERSION="${PROJECT_VERSION}" HUMANPT_GIT_REVISION="${HUMANPT_GIT_REVISION}")
# The host finds plugins in <bin>/../plugins; make sure they are built with it.
add_dependencies(humanpt humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot humanpt_plugin_remote_robot)
target_sources(humanpt PRIVATE humanpt/calibrate_camera_command.cpp humanpt/calibrate_psvs_command.cpp
  humanpt/check_mirrors_live.cpp humanpt/calibrate_handeye_command.cpp humanpt/gui_command.cpp)
target_sources(humanpt PRIVATE humanpt/cell_command.cpp)
target_link_libraries(humanpt PRIVATE humanpt_cell_calibration)
target_link_libraries(humanpt PRIVATE humanpt_camera_calibration humanpt_handeye opencv_imgcodecs)
target_include_directories(humanpt PRIVATE common)  # what the host and psvs_render share (board options)
install(TARGETS humanpt RUNTIME DESTINATION bin)

# psvs_render: writes rendered complex images and their ground truth (for samples, tests, benchmarks).
add_executable(psvs_render psvs_render/main.cpp psvs_render/board_views.cpp)
target_link_libraries(psvs_render PRIVATE humanpt_scenes humanpt_board_render humanpt_camera_calibration humanpt_report
  CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgcodecs)
target_include_directories(psvs_render PRIVATE common)
install(TARGETS psvs_render RUNTIME DESTINATION bin)
