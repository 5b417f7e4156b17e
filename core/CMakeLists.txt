add_library(humanpt_core SHARED
  src/atomic_file.cpp
  src/config.cpp
  src/detector_tuning.cpp
  src/errors.cpp
  src/geometry.cpp
  src/image_files.cpp
  src/log.cpp
  src/names.cpp
  src/numbers.cpp
  src/plugin_loader.cpp
  src/pipeline.cpp
  src/tob_layout.cpp)
target_include_directories(humanpt_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_core PUBLIC Eigen3::Eigen yaml-cpp opencv_core PRIVATE spdlog::spdlog ${CMAKE_DL_LIBS})
install(TARGETS humanpt_core LIBRARY DESTINATION lib)

# The servo law (ViSP vpServo), kept out of humanpt_core so that plugins do not pull ViSP in.
add_library(humanpt_servo SHARED src/servo.cpp src/supervisor.cpp)
target_link_libraries(humanpt_servo PUBLIC humanpt_core PRIVATE ${VISP_LIBRARIES})
target_include_directories(humanpt_servo SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
install(TARGETS humanpt_servo LIBRARY DESTINATION lib)

# The PSVS camera model (eq. 2-6), used by the detector, the pose estimators and the renderer.
add_library(humanpt_psvs_model SHARED src/psvs_model.cpp)
target_link_libraries(humanpt_psvs_model PUBLIC humanpt_core PRIVATE opencv_calib3d)
install(TARGETS humanpt_psvs_model LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
