# humanpt_add_test(<name> [SOURCES ...] [LIBS ...] [DEPENDS ...] [TIMEOUT s] [DISCOVERY_TIMEOUT s])
# One GTest executable <name> (from <name>.cpp unless SOURCES says otherwise), linked with gtest_main and
# LIBS, built after the targets in DEPENDS (the binaries or plugins it runs), its tests found by
# gtest_discover_tests with TIMEOUT as each test's limit. Every suite gets the same folder macros, so a
# test never has to ask which ones exist:
#   HUMANPT_BIN_DIR     the executables (humanpt, psvs_render, alter_emulator, ...)
#   HUMANPT_PLUGIN_DIR  the plugin modules
#   HUMANPT_SOURCE_DIR  the source tree (configs/, tests/data/)
#   HUMANPT_BUILD_DIR   the build tree
# Every TIMEOUT given here (and DISCOVERY_TIMEOUT) is multiplied by HUMANPT_TEST_TIMEOUT_SCALE, which
# scripts/test_sanitizers.sh sets to 10: a sanitizer build runs 5-13 times slower, and a limit meant to
# catch a hang in the normal build would otherwise fail a healthy test there.
set(HUMANPT_TEST_TIMEOUT_SCALE 1 CACHE STRING "Multiplies every test's TIMEOUT (10 in the sanitizer builds)")
if(NOT HUMANPT_TEST_TIMEOUT_SCALE MATCHES "^[1-9][0-9]*$")
  message(FATAL_ERROR "HUMANPT_TEST_TIMEOUT_SCALE must be a positive integer, got '${HUMANPT_TEST_TIMEOUT_SCALE}'")
endif()

# humanpt_scaled_timeout(<out-var> <seconds>): <seconds> times HUMANPT_TEST_TIMEOUT_SCALE.
function(humanpt_scaled_timeout out seconds)
  math(EXPR scaled "${seconds} * ${HUMANPT_TEST_TIMEOUT_SCALE}")
  set(${out} ${scaled} PARENT_SCOPE)
endfunction()

# humanpt_discover_tests(<target> [TIMEOUT s] [DISCOVERY_TIMEOUT s] [ENVIRONMENT e]): gtest_discover_tests
# with the limits scaled.
function(humanpt_discover_tests target)
  cmake_parse_arguments(T "" "TIMEOUT;DISCOVERY_TIMEOUT;ENVIRONMENT" "" ${ARGN})
  set(args ${target})
  if(T_DISCOVERY_TIMEOUT)
    humanpt_scaled_timeout(d ${T_DISCOVERY_TIMEOUT})
    list(APPEND args DISCOVERY_TIMEOUT ${d})
  endif()
  set(props)
  if(T_ENVIRONMENT)
    list(APPEND props ENVIRONMENT "${T_ENVIRONMENT}")
  endif()
  if(T_TIMEOUT)
    humanpt_scaled_timeout(t ${T_TIMEOUT})
    list(APPEND props TIMEOUT ${t})
  endif()
  if(props)
    list(APPEND args PROPERTIES ${props})
  endif()
  gtest_discover_tests(${args})
endfunction()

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
  foreach(key TIMEOUT DISCOVERY_TIMEOUT)
    if(T_${key})
      list(APPEND discover ${key} ${T_${key}})
    endif()
  endforeach()
  humanpt_discover_tests(${discover})
endfunction()
