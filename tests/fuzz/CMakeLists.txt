# libFuzzer targets (clang, built and run by the test itself so the gcc build is unaffected):
# the frame decoder, the log reader and the scenario loader, each for WMM_FUZZ_SECONDS (default 20) on the seed
# corpus in tests/fuzz/corpus; the test prints the number of executions. Skips without clang.
if(NOT TARGET wmm_replay)
  return()
endif()
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  return()  # the fuzz builds carry their own ASan + UBSan; run them once, in the host preset
endif()
set(WMM_FUZZ_SECONDS 20 CACHE STRING "seconds each fuzz test runs")
set(_inc "${CMAKE_SOURCE_DIR}/hal/include;${CMAKE_SOURCE_DIR}/control_core/include;${CMAKE_SOURCE_DIR}/host_sim/include;${CMAKE_SOURCE_DIR}/host_sim/replay/include")
add_test(NAME fuzz.frame_decoder
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh frame_decoder ${WMM_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/frame "${_inc}" -- ${CMAKE_CURRENT_SOURCE_DIR}/frame_decoder_fuzz.cpp)
add_test(NAME fuzz.log_reader
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh log_reader ${WMM_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/log "${_inc}" -- ${CMAKE_CURRENT_SOURCE_DIR}/log_reader_fuzz.cpp
          ${CMAKE_SOURCE_DIR}/host_sim/replay/src/log_io.cpp)
add_test(NAME fuzz.scenario_loader
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh scenario_loader ${WMM_FUZZ_SECONDS} ${CMAKE_CURRENT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/corpus/scenario "${_inc}" -- ${CMAKE_CURRENT_SOURCE_DIR}/scenario_loader_fuzz.cpp
          ${CMAKE_SOURCE_DIR}/host_sim/src/scenario.cpp)
set_tests_properties(fuzz.frame_decoder fuzz.log_reader fuzz.scenario_loader PROPERTIES TIMEOUT 180 LABELS fuzz
  PASS_REGULAR_EXPRESSION "executions in|SKIPPED")
