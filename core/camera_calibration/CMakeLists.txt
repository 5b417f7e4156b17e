# humanpt_camera_calibration: board detection (chessboard, circle grid, the paper's square grid), Zhang's
# calibration with a Ceres refinement and its uncertainty, the camera files (OpenCV, ViSP) and report plots.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d features2d)
add_library(humanpt_camera_calibration SHARED
  src/board.cpp
  src/square_grid.cpp
  src/camera_model.cpp
  src/zhang.cpp
  src/camera_files.cpp
  src/plots.cpp
  src/stereo.cpp
  src/psvs_files.cpp
  src/psvs_uncertainty.cpp
  src/tob_mirror_check.cpp
  src/through_lens.cpp)
target_include_directories(humanpt_camera_calibration PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_camera_calibration PUBLIC humanpt_core humanpt_psvs_model opencv_core
  PRIVATE humanpt_report opencv_imgproc opencv_imgcodecs opencv_calib3d opencv_features2d Ceres::ceres)
install(TARGETS humanpt_camera_calibration LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
