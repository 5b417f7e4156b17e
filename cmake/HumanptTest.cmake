# humanpt_add_test(<name> [SOURCES ...] [LIBS ...] [DEPENDS ...] [TIMEOUT s] [DISCOVERY_TIMEOUT s])
# One GTest executable <name> (from <name>.cpp unless SOURCES says otherwise), linked with gtest_main and
# LIBS, built after the targets in DEPENDS (the binaries or plugins it runs), its tests found by
# gtest_discover_tests with TIMEOUT as each test's limit. Every suite gets the same folder macros, so a
# test never has to ask which ones exist:
#   HUMANPT_BIN_DIR     the executables (humanpt, psvs_render, alter_emulator, ...)
#   HUMANPT_PLUGIN_DIR  the plugin modules
#   HUMANPT_SOURCE_DIR  the source tree (configs/, tests/data/)
#   HUMANPT_BUILD_DIR   the build tree
function(humanpt_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT;DISCOVERY_TIMEOUT" "SOURCES;LIBS;DEPENDS" ${ARGN})
  if(NOT T_SOURCES)
    set(T_SOURCES ${name}.cpp)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    HUMANPT_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    HUMANPT_PLUGIN_DIR="${HUMANPT_PLUGIN_OUTPUT_DIR}"
    HUMANPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HUMANPT_BUILD_DIR="${CMAKE_BINARY_DIR}")
  if(T_DEPENDS)
    add_dependencies(${name} ${T_DEPENDS})
  endif()
  set(discover ${name})
  if(T_DISCOVERY_TIMEOUT)
    list(APPEND discover DISCOVERY_TIMEOUT ${T_DISCOVERY_TIMEOUT})
  endif()
  if(T_TIMEOUT)
    list(APPEND discover PROPERTIES TIMEOUT ${T_TIMEOUT})
  endif()
  gtest_discover_tests(${discover})
endfunction()
