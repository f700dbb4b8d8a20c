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

# wmm-replay diff (docs/telemetry.md): two simulator runs of paper-straight-pe, the second from a
# copy of the scenario with k1 = 2.0 instead of the robot file's 1.4; and a sitl run of the first.
set(_py /usr/bin/python3)
add_test(NAME replay.diff_logs_written
  COMMAND /bin/sh -c "${_py} ${CMAKE_CURRENT_SOURCE_DIR}/with_gain.py ${_scen}/paper-straight-pe.json ${_out}/pe-k1.json 0 2.0 && $<TARGET_FILE:wmm-sim> run ${_scen}/paper-straight-pe.json --out ${_out}/diff-a --quiet --log ${_out}/diff-a.wmmlog >/dev/null && $<TARGET_FILE:wmm-sim> run ${_out}/pe-k1.json --out ${_out}/diff-b --quiet --log ${_out}/diff-b.wmmlog >/dev/null && $<TARGET_FILE:wmm-sim> run ${_scen}/paper-straight-pe.json --out ${_out}/diff-s -c sitl --quiet --log ${_out}/diff-s.wmmlog >/dev/null && echo logs-written")
set_tests_properties(replay.diff_logs_written PROPERTIES TIMEOUT 180 FIXTURES_SETUP diff_logs PASS_REGULAR_EXPRESSION logs-written)
# Exactly k1 differs, with both values; settling, max/final |e|, estimates, duration agree with
# each run's summary.json (the runner's figures); ticks per state sum to the tick count.
add_test(NAME replay.diff_one_gain_matches_the_summaries
  COMMAND ${_py} ${CMAKE_CURRENT_SOURCE_DIR}/diff_check.py $<TARGET_FILE:wmm-replay> ${_out}/diff-a.wmmlog
          ${_out}/diff-a/summary.json ${_out}/diff-b.wmmlog ${_out}/diff-b/summary.json ${_out} gains.k[0] k1 1.4 2.0)
set_tests_properties(replay.diff_one_gain_matches_the_summaries PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED diff_logs
  PASS_REGULAR_EXPRESSION "diff-check: ok")
# The same configuration through the firmware's supervisor (sitl): identical keys, other states.
add_test(NAME replay.diff_same_config_says_identical
  COMMAND /bin/sh -c "$<TARGET_FILE:wmm-replay> diff ${_out}/diff-a.wmmlog ${_out}/diff-s.wmmlog; echo rc=$?")
set_tests_properties(replay.diff_same_config_says_identical PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED diff_logs
  PASS_REGULAR_EXPRESSION "configurations identical \\(all [0-9]+ keys.*ticks \\(records\\) +6001 +6001 +0.*rc=0"
  FAIL_REGULAR_EXPRESSION "keys differ")
# A log against itself: identical, every B-A zero.
add_test(NAME replay.diff_log_with_itself
  COMMAND /bin/sh -c "echo \"B-A: $($<TARGET_FILE:wmm-replay> diff ${_out}/diff-b.wmmlog ${_out}/diff-b.wmmlog | grep -E '^  (ticks|duration|settling|max|steady|final)' | awk '{print $NF}' | sort -u | tr '\\n' ' ')end\"; $<TARGET_FILE:wmm-replay> diff ${_out}/diff-b.wmmlog ${_out}/diff-b.wmmlog")
set_tests_properties(replay.diff_log_with_itself PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED diff_logs
  PASS_REGULAR_EXPRESSION "B-A: 0 end.*configurations identical")
# --plot: PNG and SVG overlays written, SVG byte-stable across two runs.
add_test(NAME replay.diff_plot_written
  COMMAND /bin/sh -c "rm -f ${_out}/diff.png ${_out}/diff.svg ${_out}/diff2.svg && $<TARGET_FILE:wmm-replay> diff ${_out}/diff-a.wmmlog ${_out}/diff-b.wmmlog --plot ${_out}/diff.png >/dev/null && test -s ${_out}/diff.png && $<TARGET_FILE:wmm-replay> diff ${_out}/diff-a.wmmlog ${_out}/diff-b.wmmlog --plot ${_out}/diff.svg >/dev/null && $<TARGET_FILE:wmm-replay> diff ${_out}/diff-a.wmmlog ${_out}/diff-b.wmmlog --plot ${_out}/diff2.svg >/dev/null && grep -q 'diff-b.wmmlog' ${_out}/diff.svg && cmp ${_out}/diff.svg ${_out}/diff2.svg && echo plots-written")
set_tests_properties(replay.diff_plot_written PROPERTIES TIMEOUT 180 FIXTURES_REQUIRED diff_logs PASS_REGULAR_EXPRESSION plots-written)
# A truncated log: the reader's own message on stderr, then the comparison.
add_test(NAME replay.diff_truncated_log_warns
  COMMAND /bin/sh -c "head -c 5000 ${_out}/diff-a.wmmlog > ${_out}/diff-cut.wmmlog; $<TARGET_FILE:wmm-replay> diff ${_out}/diff-cut.wmmlog ${_out}/diff-a.wmmlog 2>&1; echo rc=$?")
set_tests_properties(replay.diff_truncated_log_warns PROPERTIES TIMEOUT 60 FIXTURES_REQUIRED diff_logs
  PASS_REGULAR_EXPRESSION "diff-cut.wmmlog: log truncated: [0-9]+ bytes at byte offset [0-9]+.*configurations identical.*rc=0")
