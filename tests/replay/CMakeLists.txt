# Flight-recorder logs and wmm-replay (issue 5).
if(NOT TARGET wmm_replay)
  return()
endif()
add_executable(replay_tests replay_test.cpp)
target_link_libraries(replay_tests PRIVATE wmm_replay GTest::gtest_main)
wmm_strict(replay_tests)
gtest_discover_tests(replay_tests TEST_PREFIX replay. DISCOVERY_TIMEOUT 30)

set(_bin ${CMAKE_BINARY_DIR}/host_sim)
set(_scen ${CMAKE_SOURCE_DIR}/scenarios)
set(_out ${CMAKE_CURRENT_BINARY_DIR})
# A log written by the host simulator replays bit for bit.
add_test(NAME replay.host_sim_log_is_bit_identical
  COMMAND /bin/sh -c "$<TARGET_FILE:wmm-sim> run ${_scen}/paper-straight.json --out ${_out}/hs --controller fixed --quiet --log ${_out}/hs.wmmlog >/dev/null && $<TARGET_FILE:wmm-replay> ${_out}/hs.wmmlog && $<TARGET_FILE:wmm-replay> summary ${_out}/hs.wmmlog && $<TARGET_FILE:wmm-replay> decode ${_out}/hs.wmmlog --csv ${_out}/hs.csv")
set_tests_properties(replay.host_sim_log_is_bit_identical PROPERTIES TIMEOUT 120 FIXTURES_SETUP host_sim_log
  PASS_REGULAR_EXPRESSION "6001 ticks, 17 fields each: outputs match the log bit for bit.*gaps: 0.*decode: 6001 records")
# The pe law too.
add_test(NAME replay.host_sim_log_pe_is_bit_identical
  COMMAND /bin/sh -c "$<TARGET_FILE:wmm-sim> run ${_scen}/arc-left.json --out ${_out}/pe --controller fixed --wheel-law pe --quiet --log ${_out}/pe.wmmlog >/dev/null && $<TARGET_FILE:wmm-replay> ${_out}/pe.wmmlog")
set_tests_properties(replay.host_sim_log_pe_is_bit_identical PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "outputs match the log bit for bit")
# What-if: a changed gain gives a different trace, written with its plot.
add_test(NAME replay.what_if_gain_writes_trace_and_plot
  COMMAND /bin/sh -c "rm -f ${_out}/whatif.png && $<TARGET_FILE:wmm-replay> ${_out}/hs.wmmlog --set k1=1.0 --set gamma1=0.5 --trace ${_out}/whatif.csv --plot ${_out}/whatif.png && test -s ${_out}/whatif.png && echo plot-written")
set_tests_properties(replay.what_if_gain_writes_trace_and_plot PROPERTIES TIMEOUT 120 FIXTURES_REQUIRED host_sim_log
  PASS_REGULAR_EXPRESSION "what-if \\(k1=1.0 gamma1=0.5\\): differs from the log from tick 0.*plot-written")
# A damaged log: mismatch exit codes and messages naming byte offsets.
add_test(NAME replay.truncated_log_names_offset
  COMMAND /bin/sh -c "head -c 5000 ${_out}/hs.wmmlog > ${_out}/cut.wmmlog; $<TARGET_FILE:wmm-replay> ${_out}/cut.wmmlog; echo rc=$?")
set_tests_properties(replay.truncated_log_names_offset PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED host_sim_log
  PASS_REGULAR_EXPRESSION "log truncated: [0-9]+ bytes at byte offset [0-9]+ end without a frame delimiter.*rc=0")
add_test(NAME replay.not_a_log
  COMMAND /bin/sh -c "$<TARGET_FILE:wmm-replay> ${CMAKE_SOURCE_DIR}/README.md; echo rc=$?")
set_tests_properties(replay.not_a_log PROPERTIES TIMEOUT 60 PASS_REGULAR_EXPRESSION "no log header.*rc=3")
# One LSB of θ̇_d2 at tick 1234 (payload offset 49, CRC recomputed): the first diverging tick and
# field are named and the exit status is 1.
add_test(NAME replay.mismatch_names_tick_and_field
  COMMAND /bin/sh -c "/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tamper.py ${_out}/hs.wmmlog ${_out}/tampered.wmmlog 1234 49 && $<TARGET_FILE:wmm-replay> ${_out}/tampered.wmmlog; echo rc=$?")
set_tests_properties(replay.mismatch_names_tick_and_field PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED host_sim_log
  PASS_REGULAR_EXPRESSION "MISMATCH: first diverging tick 1234 \\(record at byte offset [0-9]+\\), fields: theta2_dot.*1 of 6001 ticks differ.*rc=1")
