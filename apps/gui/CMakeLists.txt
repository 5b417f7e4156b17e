# humanpt-gui: the operator's window (Qt 6 Widgets, Debian's qt6-base-dev). It links core/session and
# Qt6::Widgets only: never ViSP's gui module or OpenCV's highgui, which Debian builds against Qt 5 (two
# Qt versions in one process break). tests/test_no_qt5 checks the process after loading the plugins.
find_package(Qt6 COMPONENTS Widgets Test)
if(NOT Qt6_FOUND)
  message(STATUS "Qt 6 not found (apt-get install qt6-base-dev): humanpt-gui is not built")
  return()
endif()
set(CMAKE_AUTOMOC ON)
add_library(humanpt_gui_lib STATIC session_runner.cpp live_view.cpp plot_strip.cpp path_page.cpp main_window.cpp
  session_runner.hpp live_view.hpp plot_strip.hpp path_page.hpp main_window.hpp
  link_readout.cpp link_readout.hpp command_page.cpp command_page.hpp calibration_pages.cpp calibration_pages.hpp
  cell_pages.cpp cell_pages.hpp)
target_include_directories(humanpt_gui_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(humanpt_gui_lib PUBLIC humanpt_session humanpt_path humanpt_psvs_model Qt6::Widgets
  PRIVATE opencv_imgproc opencv_core)
set_target_properties(humanpt_gui_lib PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The tip calibration page (core's LiveTipCalibration as a teach run's hook).
target_sources(humanpt_gui_lib PRIVATE tip_page.cpp tip_page.hpp)

add_executable(humanpt-gui main.cpp)
target_link_libraries(humanpt-gui PRIVATE humanpt_gui_lib CLI11::CLI11)
set_target_properties(humanpt-gui PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
add_dependencies(humanpt-gui humanpt_plugin_psvs_camera humanpt_plugin_tob_detector humanpt_plugin_tob_pose
  humanpt_plugin_sim_world humanpt_plugin_sim_robot humanpt_plugin_remote_robot)
install(TARGETS humanpt-gui RUNTIME DESTINATION bin)
# `humanpt gui` runs this program: build it with the CLI.
if(TARGET humanpt)
  add_dependencies(humanpt humanpt-gui)
endif()

if(HUMANPT_BUILD_TESTS AND TARGET Qt6::Test)
  add_subdirectory(tests)
endif()
