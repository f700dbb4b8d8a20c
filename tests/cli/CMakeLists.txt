# What a user sees on bad input and wrong options: exit status, message, nothing half-done
# (tests/cli/expect.sh runs one command and checks it).
if(NOT TARGET wmm-sim OR NOT TARGET wmm-replay)
  return()
endif()
set(_expect ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(_sim $<TARGET_FILE:wmm-sim>)
set(_replay $<TARGET_FILE:wmm-replay>)
set(_sc ${CMAKE_SOURCE_DIR}/scenarios)
set(_tools ${CMAKE_SOURCE_DIR}/tools)
set(_out ${CMAKE_CURRENT_BINARY_DIR})
set(_usage 64)  # kUsageError, wmm/sim/cli.hpp

function(wmm_expect name)
  add_test(NAME cli.${name} COMMAND bash ${_expect} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES TIMEOUT 120 LABELS cli)
endfunction()

# wmm-sim check reports every file and fails if any did.
wmm_expect(sim_check_reports_every_file --rc 1
  --has "paper-straight.json: ok" --has "README.md: invalid JSON" --has "corner.json: ok" --has "1 of 3 files failed"
  -- ${_sim} check ${_sc}/paper-straight.json ${CMAKE_SOURCE_DIR}/README.md ${_sc}/corner.json)
# Usage errors: one status, documented in --help.
wmm_expect(sim_unknown_option_is_usage_error --rc ${_usage} --has "--bogus"
  -- ${_sim} run ${_sc}/paper-straight.json --out ${_out}/u --bogus)
wmm_expect(sim_missing_value_is_usage_error --rc ${_usage} --has "--out"
  -- ${_sim} run ${_sc}/paper-straight.json --out)
wmm_expect(sim_help_documents_exit_status --rc 0 --has "Exit status: 0 done. 1 bad input.* ${_usage} usage error" -- ${_sim} --help)
# --log with a backend that has no fixed-point words: refused before anything is written.
wmm_expect(sim_log_refused_for_double --rc 1 --has "--log: .*use -c fixed, sitl or pil, not double"
  --no-path ${_out}/double-log --no-path ${_out}/double.wmmlog
  -- ${_sim} run ${_sc}/paper-straight.json --out ${_out}/double-log -c double --log ${_out}/double.wmmlog)
# sitl logs, and the run says where the log went.
wmm_expect(sim_log_with_sitl_says_where --rc 0 --has "log ${_out}/sitl.wmmlog \\(replay: wmm-replay"
  -- ${_sim} run ${_sc}/paper-straight.json --out ${_out}/sitl-log -c sitl --log ${_out}/sitl.wmmlog)
set_tests_properties(cli.sim_log_with_sitl_says_where PROPERTIES FIXTURES_SETUP cli_log)

# wmm-replay checks its options before any work: no replay runs, no "outputs match".
foreach(case "unknown_setting;--set;k9=1;unknown name 'k9'" "setting_without_value;--set;k1;--set 'k1': expected NAME=VALUE"
             "plot_without_trace;--plot;${_out}/p.png;--plot needs --trace")
  list(GET case 0 n)
  list(GET case 1 opt)
  list(GET case 2 val)
  list(GET case 3 msg)
  wmm_expect(replay_${n}_is_usage_error --rc ${_usage} --has "usage error: .*${msg}" --lacks "outputs match|replay: [0-9]+ ticks"
    -- ${_replay} ${_out}/sitl.wmmlog ${opt} ${val})
  set_tests_properties(cli.replay_${n}_is_usage_error PROPERTIES FIXTURES_REQUIRED cli_log)
endforeach()
wmm_expect(replay_unknown_option_is_usage_error --rc ${_usage} --has "--bogus" -- ${_replay} ${_out}/sitl.wmmlog --bogus)
wmm_expect(replay_help_documents_exit_status --rc 0 --has "${_usage} usage error" -- ${_replay} --help)

# Shell tools: an option without its value says which one.
foreach(case "demo;--scenario" "fuzz;--runs" "debug;--port" "test;--presets" "clean-room;--dir" "lint;--file")
  list(GET case 0 tool)
  list(GET case 1 opt)
  wmm_expect(tool_${tool}_option_needs_value --rc 2 --has "^${tool}: ${opt} needs a value" --lacks "unbound variable"
    -- ${_tools}/${tool} ${opt})
endforeach()

# tools/replay-plot: clear messages, no tracebacks.
wmm_expect(replay_plot_missing_file --rc 1 --has "replay-plot: ${_out}/none.csv: No such file" --lacks Traceback
  -- /usr/bin/python3 ${_tools}/replay-plot ${_out}/none.csv --out ${_out}/none.png)
file(WRITE ${_out}/not-replay.csv "t,e1\n0,1\n")
wmm_expect(replay_plot_not_a_replay_trace --rc 1 --has "not a wmm-replay trace: no column theta1_dot_log" --lacks Traceback
  --no-path ${_out}/not-replay.png
  -- /usr/bin/python3 ${_tools}/replay-plot ${_out}/not-replay.csv --out ${_out}/not-replay.png)

# tools/plot --overlay refuses two traces of different seams unless --force, and notes two
# scenarios of one seam (the ideal against the realistic plant).
add_test(NAME cli.plot_overlay_traces
  COMMAND /bin/sh -c "${_sim} run ${_sc}/paper-straight.json --out ${_out}/ov-a -q >/dev/null && ${_sim} run ${_sc}/arc-left.json --out ${_out}/ov-b -q >/dev/null && ${_sim} run ${_sc}/paper-straight.json --out ${_out}/ov-c -q --wheel-law pe >/dev/null && ${_sim} run ${_sc}/paper-straight-realistic.json --out ${_out}/ov-d -q >/dev/null && echo traces-written")
set_tests_properties(cli.plot_overlay_traces PROPERTIES TIMEOUT 120 LABELS cli FIXTURES_SETUP cli_overlay PASS_REGULAR_EXPRESSION traces-written)
wmm_expect(plot_overlay_refuses_other_seam --rc 1 --has "follow different seams \\(paper-straight against arc-left: [XY]_R differs"
  --has "--force" --no-path ${_out}/ov-ab
  -- /usr/bin/python3 ${_tools}/plot ${_out}/ov-a/trace.csv --overlay ${_out}/ov-b/trace.csv --out ${_out}/ov-ab --formats png)
wmm_expect(plot_overlay_forced_warns --rc 0 --has "warning: overlaying different seams" --has "ov-abf/paths.png"
  -- /usr/bin/python3 ${_tools}/plot ${_out}/ov-a/trace.csv --overlay ${_out}/ov-b/trace.csv --out ${_out}/ov-abf --formats png --force)
wmm_expect(plot_overlay_same_scenario --rc 0 --lacks "warning" --has "ov-ac/errors.png"
  -- /usr/bin/python3 ${_tools}/plot ${_out}/ov-a/trace.csv --overlay ${_out}/ov-c/trace.csv --labels paper pe --out ${_out}/ov-ac --formats png)
wmm_expect(plot_overlay_one_seam_two_scenarios --rc 0 --has "note: two scenarios of one seam \\(paper-straight against paper-straight-realistic\\)"
  --has "ov-ad/paths.png"
  -- /usr/bin/python3 ${_tools}/plot ${_out}/ov-a/trace.csv --overlay ${_out}/ov-d/trace.csv --out ${_out}/ov-ad --formats png)
set_tests_properties(cli.plot_overlay_refuses_other_seam cli.plot_overlay_forced_warns cli.plot_overlay_same_scenario
  cli.plot_overlay_one_seam_two_scenarios
  PROPERTIES FIXTURES_REQUIRED cli_overlay)

# Sweeps: messages in words, times in their shortest form, grid or sampled from the sweep file.
wmm_expect(sweep_says_runs_of_total --rc 0 --has "sweep paper-straight-realistic: 20 of 20 runs on" --lacks "shard 0/1"
  --file-lacks ${_out}/sweep/runs.csv "[0-9]\\.[0-9]*0000000[0-9]"
  -- ${_sim} sweep ${CMAKE_SOURCE_DIR}/sweeps/ci-small.json --out ${_out}/sweep -q)
set_tests_properties(cli.sweep_says_runs_of_total PROPERTIES FIXTURES_SETUP cli_sweep)
wmm_expect(sweep_shard_says_which --rc 0 --has "sweep paper-straight-realistic: shard 1/4: 5 of 20 runs on"
  -- ${_sim} sweep ${CMAKE_SOURCE_DIR}/sweeps/ci-small.json --out ${_out}/sweep-1of4 --shard 1/4 -q)
wmm_expect(sweep_plot_kinds_from_sweep_file --rc 0
  --has "true_wheel_radius_m sampled, offset_heading_deg sampled, k1 grid" --has "sweep.png"
  -- /usr/bin/python3 ${_tools}/sweep-plot ${_out}/sweep --out ${_out}/sweep-plots)
set_tests_properties(cli.sweep_plot_kinds_from_sweep_file PROPERTIES FIXTURES_REQUIRED cli_sweep)
# A relative grid value is the decimal product (0.025 × 1.8 = 0.045), printed as such.
wmm_expect(sweep_relative_grid_values_are_decimal --rc 0
  --file-has ${_out}/relative/runs.csv "^0,0\\.0175," --file-has ${_out}/relative/runs.csv "^1,0\\.045,"
  -- ${_sim} sweep ${CMAKE_CURRENT_SOURCE_DIR}/relative-grid.sweep.json --out ${_out}/relative -q)

# wmm-replay diff: two logs or a usage error; a missing or unreadable log is named, exit 1.
wmm_expect(replay_diff_one_file_is_usage_error --rc ${_usage} --has "log_b is required" --lacks "configuration"
  -- ${_replay} diff ${_out}/sitl.wmmlog)
wmm_expect(replay_diff_missing_file --rc 3 --has "error: ${_out}/none.wmmlog: no such file" --lacks "configuration"
  -- ${_replay} diff ${_out}/sitl.wmmlog ${_out}/none.wmmlog)
wmm_expect(replay_diff_not_a_log --rc 3 --has "error: ${CMAKE_SOURCE_DIR}/README.md: no log header" --lacks "configuration"
  -- ${_replay} diff ${CMAKE_SOURCE_DIR}/README.md ${_out}/sitl.wmmlog)
wmm_expect(replay_diff_plot_needs_png_or_svg --rc ${_usage} --has "usage error: --plot .*must end in .png or .svg"
  --lacks "configuration" --no-path ${_out}/d.pdf
  -- ${_replay} diff ${_out}/sitl.wmmlog ${_out}/sitl.wmmlog --plot ${_out}/d.pdf)
wmm_expect(replay_diff_help --rc 0 --has "log_a" --has "--plot" --has "--json" -- ${_replay} diff --help)
set_tests_properties(cli.replay_diff_one_file_is_usage_error cli.replay_diff_missing_file cli.replay_diff_not_a_log
  cli.replay_diff_plot_needs_png_or_svg PROPERTIES FIXTURES_REQUIRED cli_log)
