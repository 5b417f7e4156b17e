# cmake -DTESTS_FILE=<gtest_discover_tests' file> -DEXPECTED=<seconds> -P check_test_timeouts.cmake
# Fails unless every TIMEOUT the file gives its tests is EXPECTED (and there is at least one): the check that a
# suite's limit reaches ctest scaled by HUMANPT_TEST_TIMEOUT_SCALE (cmake/HumanptTest.cmake).
if(NOT EXISTS "${TESTS_FILE}")
  message(FATAL_ERROR "${TESTS_FILE}: not found (the suite's tests were not discovered)")
endif()
file(READ "${TESTS_FILE}" text)
string(REGEX MATCHALL "TIMEOUT [0-9]+" limits "${text}")
list(LENGTH limits n)
if(n EQUAL 0)
  message(FATAL_ERROR "${TESTS_FILE}: no TIMEOUT property")
endif()
foreach(l IN LISTS limits)
  if(NOT l STREQUAL "TIMEOUT ${EXPECTED}")
    message(FATAL_ERROR "${TESTS_FILE}: ${l}, expected TIMEOUT ${EXPECTED}")
  endif()
endforeach()
message(STATUS "${n} tests with TIMEOUT ${EXPECTED}")
