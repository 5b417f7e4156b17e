# Writes a copy of a real plugin cut to KEEP bytes (or to half its size when KEEP is "half"): the
# truncated .so that made the host die of SIGBUS inside dlopen.
file(SIZE "${IN}" size)
if(KEEP STREQUAL "half")
  math(EXPR KEEP "${size} / 2")
endif()
configure_file("${IN}" "${OUT}" COPYONLY)
execute_process(COMMAND truncate -s ${KEEP} "${OUT}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "truncate -s ${KEEP} ${OUT} failed")
endif()
