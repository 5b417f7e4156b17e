# Unit tests of the session's parts without the loop.
add_executable(test_session_units test_supervisor.cpp test_safety.cpp test_recording.cpp
  test_live_controls.cpp test_latest_slot.cpp)
target_link_libraries(test_session_units PRIVATE humanpt_session GTest::gtest_main)
gtest_discover_tests(test_session_units)

# fault_mock: a real plugin library whose four components fail on request (see its header comment).
set(FAULT_MOCK_DIR ${CMAKE_CURRENT_BINARY_DIR}/fault_mock)
add_library(test_plugin_fault_mock MODULE plugins/fault_mock.cpp)
set_target_properties(test_plugin_fault_mock PROPERTIES PREFIX "" OUTPUT_NAME humanpt_fault_mock
  LIBRARY_OUTPUT_DIRECTORY ${FAULT_MOCK_DIR} CXX_VISIBILITY_PRESET hidden)
target_link_libraries(test_plugin_fault_mock PRIVATE humanpt_core)

# The session's fault paths and signals through the real binary.
add_executable(test_session_faults test_session_faults.cpp)
target_link_libraries(test_session_faults PRIVATE humanpt_test_support GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(test_session_faults PRIVATE ${PROJECT_SOURCE_DIR}/core/include)  # build_speed.hpp
target_compile_definitions(test_session_faults PRIVATE HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  FAULT_MOCK_DIR="${FAULT_MOCK_DIR}" HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_session_faults humanpt test_plugin_fault_mock)
humanpt_discover_tests(test_session_faults TIMEOUT 120)
