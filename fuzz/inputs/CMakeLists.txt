# The input fuzz targets of issue 11: the config loader (every section), the CSV readers, the
# calibration files, the image source on arbitrary bytes, the detector on arbitrary pixels. The libraries under test come from this
# clang build, instrumented for coverage by scripts/fuzz_inputs.sh (CMAKE_CXX_FLAGS).
foreach(t config csv files image detector)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_compile_options(fuzz_${t} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_config PRIVATE humanpt_core humanpt_session humanpt_detector humanpt_pose
  humanpt_calibration humanpt_cell_calibration humanpt_psvs_render humanpt_operator humanpt_sim_robot_lib
  humanpt_alter_robot_lib humanpt_remote_proto humanpt_remote_server)
# AlterParams and RemoteParams are read by their plugins' own code (not installed headers).
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/plugins/puma_alter/src
  ${PROJECT_SOURCE_DIR}/plugins/remote_robot/src)
target_link_libraries(fuzz_csv PRIVATE humanpt_report humanpt_calibration humanpt_operator humanpt_handeye)
target_link_libraries(fuzz_files PRIVATE humanpt_camera_calibration humanpt_cell_calibration humanpt_handeye)
target_link_libraries(fuzz_image PRIVATE humanpt_psvs_sources)
target_link_libraries(fuzz_detector PRIVATE humanpt_detector humanpt_pose)
