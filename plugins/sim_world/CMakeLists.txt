# The simulated cell: the operator moving the TOB (operator_path.cpp) and the rendered camera view; a calibration
# board seen by a plain flange camera (board_scene.cpp).
add_library(humanpt_operator SHARED src/operator_path.cpp)
target_include_directories(humanpt_operator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_operator PUBLIC humanpt_core)
install(TARGETS humanpt_operator LIBRARY DESTINATION lib)

humanpt_add_plugin(sim_world SOURCES src/scene_source.cpp src/board_scene.cpp
  LIBS humanpt_operator humanpt_psvs_render humanpt_board_render humanpt_cell_calibration)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
