# The station generator and the acquisition on the simulator's plugins (loaded at run time, as the host
# does: core links no plugin) and on the session tests' fault_mock plugin.
add_executable(test_cell_stations test_stations.cpp test_acquisition.cpp)
add_executable(test_cell_bundle test_bundle.cpp)
target_link_libraries(test_cell_bundle PRIVATE humanpt_cell_calibration GTest::gtest_main)
target_compile_definitions(test_cell_bundle PRIVATE HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}" HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cell_bundle humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot)
humanpt_discover_tests(test_cell_bundle TIMEOUT 300)
target_link_libraries(test_cell_stations PRIVATE humanpt_cell_calibration humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_cell_stations PRIVATE HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}"
  FAULT_MOCK_DIR="${CMAKE_BINARY_DIR}/core/session/tests/fault_mock" HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cell_stations humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot test_plugin_fault_mock)
humanpt_discover_tests(test_cell_stations TIMEOUT 240)

# The live hand-eye's board acquisition on the simulator (sim_world:board, sim_robot).
add_executable(test_cell_board test_board_run.cpp)
target_link_libraries(test_cell_board PRIVATE humanpt_cell_calibration GTest::gtest_main)
target_compile_definitions(test_cell_board PRIVATE HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}" HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cell_board humanpt_plugin_sim_world humanpt_plugin_sim_robot)
humanpt_discover_tests(test_cell_board TIMEOUT 300)

# The two commands as processes (needs the humanpt binary and its plugins).
add_executable(test_cell_commands test_cell_commands.cpp)
target_link_libraries(test_cell_commands PRIVATE humanpt_session humanpt_psvs_model humanpt_test_support GTest::gtest_main)
target_compile_definitions(test_cell_commands PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_cell_commands humanpt psvs_render)
humanpt_discover_tests(test_cell_commands TIMEOUT 300)
