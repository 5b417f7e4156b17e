# alter_emulator: the controller side of ALTER on a pty, driving the ODE-simulated PUMA.
add_executable(alter_emulator main.cpp emulator.cpp)
target_link_libraries(alter_emulator PRIVATE humanpt_alter_protocol humanpt_sim_robot_lib CLI11::CLI11 yaml-cpp)
install(TARGETS alter_emulator RUNTIME DESTINATION bin)
