# sim_robot: PUMA 762 kinematics, the ODE arm behind RobotInterface, and its plugin.
add_library(humanpt_puma_kinematics SHARED src/puma_kinematics.cpp src/puma_arm.cpp)
target_include_directories(humanpt_puma_kinematics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(humanpt_puma_kinematics PUBLIC humanpt_core)
install(TARGETS humanpt_puma_kinematics LIBRARY DESTINATION lib)

# The ODE arm and SimRobot as a static library (position independent, hidden symbols), so that the
# plugin module, the tests and the benchmark use the same code: a MODULE library cannot be linked.
add_library(humanpt_sim_robot_lib STATIC src/ode_arm.cpp src/sim_robot.cpp src/sim_robot_config.cpp)
set_target_properties(humanpt_sim_robot_lib PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
# Its public header (SimRobot, used by the ALTER emulator) is in include/humanpt/sim_robot; ode_arm.hpp stays private.
target_include_directories(humanpt_sim_robot_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(humanpt_sim_robot_lib PUBLIC humanpt_puma_kinematics PkgConfig::ODE)

humanpt_add_plugin(sim_robot SOURCES src/plugin.cpp LIBS humanpt_sim_robot_lib)

if(HUMANPT_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(HUMANPT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_sim_robot bench/bench_sim_robot.cpp)
  target_include_directories(bench_sim_robot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(bench_sim_robot PRIVATE humanpt_sim_robot_lib benchmark::benchmark)
endif()
