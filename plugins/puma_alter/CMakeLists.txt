# puma_alter: the PUMA 762 behind its ALTER serial port. The protocol and the serial line are a static
# library so that the plugin, the emulator, the tests and the fuzzer share one codec.
add_library(humanpt_alter_protocol STATIC src/alter_protocol.cpp src/serial_port.cpp)
set_target_properties(humanpt_alter_protocol PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Public: the codec (include/humanpt/alter/alter_protocol.hpp); the serial line stays private to the plugin.
target_include_directories(humanpt_alter_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(humanpt_alter_protocol PUBLIC humanpt_core)

add_library(humanpt_alter_robot_lib STATIC src/alter_robot.cpp src/alter_config.cpp)
set_target_properties(humanpt_alter_robot_lib PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(humanpt_alter_robot_lib PUBLIC humanpt_alter_protocol humanpt_puma_kinematics ${CMAKE_DL_LIBS})

humanpt_add_plugin(puma_alter SOURCES src/plugin.cpp LIBS humanpt_alter_robot_lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()
