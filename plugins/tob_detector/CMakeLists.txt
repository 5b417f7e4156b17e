# The TOB detector: segmentation (segmentation.cpp), pairing and labels (pairing.cpp), tracking (tob_detector.cpp).
add_library(humanpt_detector SHARED src/detector_params.cpp src/segmentation.cpp src/thresholds.cpp src/disc_fit.cpp src/pairing.cpp
  src/tob_detector.cpp)
target_include_directories(humanpt_detector PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_detector PUBLIC humanpt_psvs_model opencv_core PRIVATE opencv_imgcodecs)
install(TARGETS humanpt_detector LIBRARY DESTINATION lib)

humanpt_add_plugin(tob_detector SOURCES src/plugin.cpp LIBS humanpt_detector)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
