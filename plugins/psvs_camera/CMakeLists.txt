# The synthetic renderer and the image-source plugin. (The PSVS camera model, eq. 2-6, is core:
# humanpt_psvs_model in core/CMakeLists.txt.)
add_library(humanpt_psvs_render SHARED src/renderer.cpp src/disc_raster.cpp src/pose_bound.cpp)
target_include_directories(humanpt_psvs_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_psvs_render PUBLIC humanpt_psvs_model PRIVATE opencv_imgproc)

# Reproducible test scenes (psvs_render, benchmarks, tests).
add_library(humanpt_scenes SHARED src/scenes.cpp)
target_link_libraries(humanpt_scenes PUBLIC humanpt_psvs_render)

# The image sources as a static library (position independent, hidden symbols), so that the plugin
# module and the tests use the same code: a MODULE library cannot be linked into a test.
add_library(humanpt_psvs_sources STATIC src/image_sources.cpp)
set_target_properties(humanpt_psvs_sources PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(humanpt_psvs_sources PUBLIC humanpt_psvs_render opencv_videoio
                      PRIVATE opencv_imgcodecs opencv_imgproc)

humanpt_add_plugin(psvs_camera
  SOURCES src/plugin.cpp
  LIBS humanpt_psvs_sources)

install(TARGETS humanpt_psvs_render humanpt_scenes LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()

# Rendered calibration boards with ground truth (camera calibration tests and benchmarks).
add_library(humanpt_board_render SHARED src/board_render.cpp)
target_include_directories(humanpt_board_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_board_render PUBLIC humanpt_psvs_model PRIVATE opencv_imgproc)
install(TARGETS humanpt_board_render LIBRARY DESTINATION lib)
