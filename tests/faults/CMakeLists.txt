# The fault table of docs/faults.md: one test per row, each a closed-loop run of the paper
# scenario with the firmware's lockstep node in-process (the sitl backend).
if(NOT TARGET wmm_pil)
  return()
endif()
add_executable(fault_tests fault_table_test.cpp fault_file_test.cpp)
target_link_libraries(fault_tests PRIVATE wmm_pil wmm_wire GTest::gtest_main)
target_compile_definitions(fault_tests PRIVATE WMM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
wmm_strict(fault_tests)
gtest_discover_tests(fault_tests TEST_PREFIX faults. DISCOVERY_TIMEOUT 30)

# The command line: a fault scenario, a wmm-faults/1 file, and a core-only backend refusing faults.
set(_sim $<TARGET_FILE:wmm-sim>)
set(_sc ${CMAKE_SOURCE_DIR}/scenarios)
add_test(NAME faults.cli.scenario_faults
  COMMAND ${_sim} run ${_sc}/faults/seam-lost.json --out ${CMAKE_CURRENT_BINARY_DIR}/seam-lost -c sitl)
set_tests_properties(faults.cli.scenario_faults PROPERTIES
  PASS_REGULAR_EXPRESSION "supervisor: final state safe_stop, 3 events: tick 0 state tracking; tick 1005 error supervisor stop \\(cause sensor_invalid\\)")
add_test(NAME faults.cli.faults_file
  COMMAND ${_sim} run ${_sc}/paper-straight.json --out ${CMAKE_CURRENT_BINARY_DIR}/frame-drop -c sitl
          --faults ${_sc}/faults/frame-drop.faults.json)
set_tests_properties(faults.cli.faults_file PROPERTIES
  PASS_REGULAR_EXPRESSION "supervisor: final state fault, [0-9]+ events: tick 0 state tracking; tick 300 no actuator frame; tick 301 error sequence gap")
add_test(NAME faults.cli.fixed_refuses
  COMMAND ${_sim} run ${_sc}/faults/seam-lost.json --out ${CMAKE_CURRENT_BINARY_DIR}/refused -c fixed)
set_tests_properties(faults.cli.fixed_refuses PROPERTIES
  PASS_REGULAR_EXPRESSION "fault seam_invalid needs the firmware's supervisor: run with --controller sitl or --pil")

# The log records the event: a fault run's flight-recorder log (the node's own records, with the
# held seam reading of the ride-through) replays bit for bit and its summary lists the stop.
if(TARGET wmm-replay)
  set(_log ${CMAKE_CURRENT_BINARY_DIR}/seam-lost.wmmlog)
  add_test(NAME faults.cli.log_replays
    COMMAND /bin/sh -c "\"$1\" run \"$2\" --out \"$3\" -c sitl -q --log \"$4\" && \"$5\" \"$4\" && \"$5\" summary \"$4\""
            sh ${_sim} ${_sc}/faults/seam-lost.json ${CMAKE_CURRENT_BINARY_DIR}/seam-lost-log ${_log} $<TARGET_FILE:wmm-replay>)
  set_tests_properties(faults.cli.log_replays PROPERTIES
    PASS_REGULAR_EXPRESSION "replay: 1005 ticks, 17 fields each: outputs match the log bit for bit.*tick 500: sensor invalid.*tick 1005: state tracking -> safe_stop")
endif()
