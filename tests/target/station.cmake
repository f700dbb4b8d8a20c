# wmm-station (host preset, WMM_HOST_BUILD_DIR; the reset case also uses its wmm-wire-gen)
# against wmm_board_stub under QEMU through tools/qemu-board: the operator's use case end to end
# (docs/station.md).
if(NOT WMM_ARM_CPU STREQUAL "m4")
  return()
endif()
set(_station ${WMM_HOST_BUILD_DIR}/host_sim/station/wmm-station)
set(_replay ${WMM_HOST_BUILD_DIR}/host_sim/replay/wmm-replay)
foreach(case "weld;weld: armed -> tracking -> safe_stop \\(stop_request\\), log replays bit for bit"
             "refused;refused: the loader's refusal never reached the board"
             "limits;limits: the board stopped on the file's reach limit and refused a zero one by name"
             "stop;stop: [0-9]+ safe_stop records braked, holding, torch off"
             "segments;segments: two welds, two segments, both replay"
             "killed;killed: exit 1, the partial log is whole and replays"
             "silent;silent: status timed out with a message, exit 1"
             "reset;reset: two resets reported, a new segment at each, all replay"
             "operate;operate: status, upload, start, stop, clear, start, stop, record, monitor all as documented")
  list(GET case 0 name)
  list(GET case 1 expect)
  add_test(NAME station.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/station_qemu.sh ${name} ${CMAKE_SOURCE_DIR} $<TARGET_FILE:wmm_board_stub>
            ${_station} ${_replay} ${CMAKE_CURRENT_BINARY_DIR}/station_${name})
  set_tests_properties(station.${name} PROPERTIES TIMEOUT 90 LABELS qemu PASS_REGULAR_EXPRESSION "${expect}"
                       FAIL_REGULAR_EXPRESSION "FAIL: ")
endforeach()
