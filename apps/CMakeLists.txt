# humanpt: the thin host (CLI parsing and printing). It links only core libraries (the loop is
# core/session); every role comes from a plugin named in the config.
add_executable(humanpt humanpt/main.cpp humanpt/detect_command.cpp humanpt/run_command.cpp
  humanpt/robot_server_command.cpp humanpt/keygen_command.cpp humanpt/path_command.cpp
  humanpt/calibrate_command.cpp humanpt/replay_command.cpp humanpt/session_print.cpp)
target_link_libraries(humanpt PRIVATE humanpt_session humanpt_path humanpt_calibration humanpt_remote_server cppzmq CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(humanpt PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
# The host finds plugins in <bin>/../plugins; make sure they are built with it.
add_dependencies(humanpt humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot humanpt_plugin_remote_robot)
target_sources(humanpt PRIVATE humanpt/calibrate_camera_command.cpp humanpt/calibrate_psvs_command.cpp)
target_link_libraries(humanpt PRIVATE humanpt_camera_calibration opencv_imgcodecs)
install(TARGETS humanpt RUNTIME DESTINATION bin)

# psvs_render: writes rendered complex images and their ground truth (for samples, tests, benchmarks).
add_executable(psvs_render psvs_render/main.cpp)
target_link_libraries(psvs_render PRIVATE humanpt_scenes CLI11::CLI11 nlohmann_json::nlohmann_json opencv_imgcodecs)
install(TARGETS psvs_render RUNTIME DESTINATION bin)
