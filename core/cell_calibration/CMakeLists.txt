# humanpt_cell_calibration: calibration stations around a target, their acquisition on the robot (sim or
# real, through the RobotInterface), and the cell from the TOB alone (bundle adjustment, check-cell).
add_library(humanpt_cell_calibration SHARED
  src/stations.cpp
  src/acquisition.cpp
  src/bundle.cpp
  src/cell_config.cpp
  src/check.cpp
  src/campaign.cpp
  src/calibrate.cpp
  src/cell_files.cpp
  src/cell_plots.cpp
  src/handeye_init.cpp
  src/board_target.cpp
  src/board_run.cpp)
target_include_directories(humanpt_cell_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_cell_calibration PUBLIC humanpt_core humanpt_session humanpt_psvs_model humanpt_report humanpt_handeye
  PRIVATE Ceres::ceres visp_core visp_vision opencv_imgcodecs)
target_include_directories(humanpt_cell_calibration SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
install(TARGETS humanpt_cell_calibration LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
