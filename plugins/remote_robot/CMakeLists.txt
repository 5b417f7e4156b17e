# remote_robot: the ZeroMQ wire schema, the client plugin ("remote") and the server behind
# `humanpt robot-server`. Static, position independent, hidden symbols: the plugin module, the host and
# the tests link the same code.
add_library(humanpt_remote_proto STATIC src/schema.cpp src/curve_keys.cpp src/remote_robot.cpp)
set_target_properties(humanpt_remote_proto PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Public (include/humanpt/remote): the schema, the server, its log and the key files, for the host, the
# fuzzers and the tests; the client (remote_robot.hpp) stays private.
target_include_directories(humanpt_remote_proto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(humanpt_remote_proto PUBLIC humanpt_core cppzmq)

# The server saturates with the core's saturate() (humanpt_servo).
add_library(humanpt_remote_server STATIC src/robot_server.cpp src/server_params.cpp src/rate_limited_log.cpp)
set_target_properties(humanpt_remote_server PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(humanpt_remote_server PUBLIC humanpt_remote_proto humanpt_servo)

humanpt_add_plugin(remote_robot SOURCES src/plugin.cpp LIBS humanpt_remote_proto)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
