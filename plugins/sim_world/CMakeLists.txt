# The simulated cell: the operator moving the TOB (operator_path.cpp) and the rendered camera view.
add_library(humanpt_operator SHARED src/operator_path.cpp)
target_include_directories(humanpt_operator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_operator PUBLIC humanpt_core)
install(TARGETS humanpt_operator LIBRARY DESTINATION lib)

humanpt_add_plugin(sim_world SOURCES src/scene_source.cpp LIBS humanpt_operator humanpt_psvs_render)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
