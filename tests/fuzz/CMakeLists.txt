# libFuzzer targets (clang, built and run by the test itself so the gcc build is unaffected), one
# CTest fuzz.NAME per line of targets.txt (the frame decoder, the log reader, the scenario loader,
# ...), each for WMM_FUZZ_SECONDS (default 20) on its seed corpus in tests/fuzz/corpus; the test
# prints the number of executions. Skips without clang. tools/fuzz runs them longer (10 million
# executions each by default).
if(NOT TARGET wmm_replay)
  return()
endif()
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  return()  # the fuzz builds carry their own ASan + UBSan; run them once, in the host preset
endif()
set(WMM_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz test runs")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/targets.txt _lines REGEX "^[a-z]")
set(_inc "")
set(_tests "")
foreach(_line ${_lines})
  string(REGEX REPLACE "[ \t]+" ";" _words "${_line}")
  list(POP_FRONT _words _name)
  if(_name STREQUAL "include")
    foreach(_d ${_words})
      list(APPEND _inc ${CMAKE_SOURCE_DIR}/${_d})
    endforeach()
    continue()
  endif()
  list(POP_FRONT _words _seeds _max_len)
  list(TRANSFORM _words PREPEND ${CMAKE_SOURCE_DIR}/)
  add_test(NAME fuzz.${_name}
    COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --max-len ${_max_len} ${_name} ${WMM_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${_seeds} "${_inc}" -- ${_words})
  list(APPEND _tests fuzz.${_name})
endforeach()
set_tests_properties(${_tests} PROPERTIES TIMEOUT 600 LABELS fuzz PASS_REGULAR_EXPRESSION "executions in|SKIPPED")
