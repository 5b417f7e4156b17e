# Accuracy experiment (prints a table) and speed benchmarks (Google Benchmark, baselines in the same run).
add_executable(bench_accuracy accuracy.cpp)
target_link_libraries(bench_accuracy PRIVATE humanpt_detector humanpt_pose humanpt_scenes CLI11::CLI11)

find_package(benchmark REQUIRED)

add_executable(bench_speed speed.cpp)
target_link_libraries(bench_speed PRIVATE humanpt_detector humanpt_pose humanpt_scenes benchmark::benchmark
  humanpt_camera_calibration humanpt_board_render opencv_calib3d opencv_imgproc ${VISP_LIBRARIES})
target_include_directories(bench_speed SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})

add_executable(bench_simulation simulation.cpp)
target_link_libraries(bench_simulation PRIVATE humanpt_session humanpt_report humanpt_psvs_render humanpt_detector humanpt_pose CLI11::CLI11)
add_dependencies(bench_simulation humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)

# Camera calibration figures (docs/calibration.md): accuracy and SDs over seeds, detector speed.
add_executable(bench_calibration calibration.cpp corner_study.cpp psvs_study.cpp handeye.cpp)
target_compile_definitions(bench_calibration PRIVATE HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(bench_calibration PRIVATE humanpt_camera_calibration humanpt_handeye humanpt_cell_calibration
  humanpt_board_render humanpt_scenes humanpt_detector opencv_calib3d opencv_imgcodecs
  opencv_imgproc CLI11::CLI11)

# The cell from the TOB and the robot alone (docs/calibration.md): accuracy against the simulator's truth.
add_executable(bench_cell_calibration cell_calibration.cpp)
target_link_libraries(bench_cell_calibration PRIVATE humanpt_cell_calibration CLI11::CLI11)
add_dependencies(bench_cell_calibration humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)

# What the operator's window costs the loop (docs/operator.md); built with the window (Qt 6).
if(TARGET humanpt_gui_lib)
  add_executable(bench_gui_latency gui_latency.cpp)
  target_link_libraries(bench_gui_latency PRIVATE humanpt_gui_lib benchmark::benchmark)
  target_compile_definitions(bench_gui_latency PRIVATE HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(bench_gui_latency humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
    humanpt_plugin_sim_world humanpt_plugin_sim_robot)
endif()

# What the tip calibration's per-cycle hook costs the loop, the CLI's against the window's (docs/operator.md).
add_executable(bench_tip_hook tip_hook.cpp)
target_link_libraries(bench_tip_hook PRIVATE humanpt_session humanpt_calibration CLI11::CLI11)
