# humanpt_session: the cell as one session (the loop, the stop guard, signals, the replay's control law).
add_library(humanpt_session SHARED
  src/params.cpp
  src/safety.cpp
  src/path_follower.cpp
  src/session.cpp
  src/session_loop.cpp
  src/session_report.cpp
  src/live_controls.cpp
  src/live_view.cpp
  src/session_live.cpp
  src/replay_params.cpp)
target_include_directories(humanpt_session PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_session PUBLIC humanpt_core humanpt_servo humanpt_report humanpt_calibration
  PRIVATE nlohmann_json::nlohmann_json)
install(TARGETS humanpt_session LIBRARY DESTINATION lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
