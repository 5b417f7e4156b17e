# humanpt_handeye: hand-eye calibration (camera on the flange, fTc) from robot poses and views of a fixed
# target: pose files, closed-form methods (OpenCV, ViSP), the Ceres refinement, the report.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d)
add_library(humanpt_handeye SHARED
  src/pose_files.cpp
  src/closed_form.cpp
  src/refine.cpp
  src/solver.cpp
  src/target_order.cpp
  src/report.cpp
  src/intrinsics.cpp)
target_include_directories(humanpt_handeye PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_handeye PUBLIC humanpt_core humanpt_camera_calibration
  PRIVATE humanpt_report
  PRIVATE opencv_calib3d opencv_imgproc opencv_imgcodecs Ceres::ceres yaml-cpp visp_core visp_vision nlohmann_json::nlohmann_json)
target_include_directories(humanpt_handeye SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
install(TARGETS humanpt_handeye LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
