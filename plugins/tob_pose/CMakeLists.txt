# TOB pose estimators: eq. 7-8 and the rigid-model fit (Ceres).
add_library(humanpt_pose SHARED src/tob_pose.cpp)
target_include_directories(humanpt_pose PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_pose PUBLIC humanpt_psvs_model PRIVATE Ceres::ceres)
install(TARGETS humanpt_pose LIBRARY DESTINATION lib)

humanpt_add_plugin(tob_pose SOURCES src/plugin.cpp LIBS humanpt_pose)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
