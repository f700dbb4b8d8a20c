# Firmware suite on the m4 build: processor-in-the-loop. The host preset's wmm-pil-compare
# runs a scenario with the SIL fixed backend and with the wmm_qemu image under QEMU and fails
# unless every tick's RawOutputs match bit for bit.
if(NOT WMM_ARM_CPU STREQUAL "m4")
  return()
endif()
set(_pil_compare ${WMM_HOST_BUILD_DIR}/host_sim/pil/wmm-pil-compare)
set(_scenarios ${CMAKE_SOURCE_DIR}/scenarios)

# Full scenarios over the semihosting transport (fast).
foreach(case "paper-straight;paper" "paper-straight;pe" "arc-left;paper" "arc-left;pe" "paper-straight-realistic;pe")
  list(GET case 0 scenario)
  list(GET case 1 law)
  add_test(NAME pil.identity.${scenario}.${law}
    COMMAND ${_pil_compare} ${_scenarios}/${scenario}.json --wheel-law ${law} --firmware $<TARGET_FILE:wmm_qemu>)
  set_tests_properties(pil.identity.${scenario}.${law} PROPERTIES
    TIMEOUT 120 LABELS "qemu;identity;pil" PASS_REGULAR_EXPRESSION "SIL and PIL identical")
endforeach()

# The board's transport, USART1 (~250 ticks/s under QEMU): a short run of the same comparison.
add_test(NAME pil.identity.usart.paper-straight
  COMMAND ${_pil_compare} ${_scenarios}/paper-straight.json --duration 10 --transport usart
          --firmware $<TARGET_FILE:wmm_qemu>)
set_tests_properties(pil.identity.usart.paper-straight PROPERTIES
  TIMEOUT 120 LABELS "qemu;identity;pil" PASS_REGULAR_EXPRESSION "SIL and PIL identical")

# A one-hour weld (about a minute under QEMU): identical, no link error across five wraps of the
# sequence numbers, a steady stack watermark, estimates inside their bounds.
add_test(NAME pil.long_weld
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/long_weld.sh ${_pil_compare} ${WMM_HOST_BUILD_DIR}/host_sim/wmm-sim
          $<TARGET_FILE:wmm_qemu> ${_scenarios}/long/weld-1h.json ${CMAKE_CURRENT_BINARY_DIR}/long_weld)
set_tests_properties(pil.long_weld PROPERTIES TIMEOUT 600 LABELS "qemu;pil;long"
                     PASS_REGULAR_EXPRESSION "long weld: 360001 ticks, SIL and PIL identical" FAIL_REGULAR_EXPRESSION "FAIL: ")

# The comparison can fail: one LSB of one initial estimate must show up.
add_test(NAME pil.detects_difference
  COMMAND ${_pil_compare} ${_scenarios}/paper-straight.json --duration 2 --perturb-pil --firmware $<TARGET_FILE:wmm_qemu>)
set_tests_properties(pil.detects_difference PROPERTIES
  TIMEOUT 60 LABELS "qemu;pil" PASS_REGULAR_EXPRESSION "SIL and PIL DIFFER")

# The firmware detects each link fault the host injects into its sensor frames and reports it
# (an Error frame the host turns into a failed run naming it): never a silent skip.
foreach(case "drop;sequence gap" "duplicate;duplicate frame" "corrupt;corrupted frames")
  list(GET case 0 kind)
  list(GET case 1 expect)
  foreach(transport semihost usart)
    add_test(NAME pil.firmware_detects_${kind}.${transport}
      COMMAND ${_pil_compare} ${_scenarios}/paper-straight.json --duration 2 --transport ${transport}
              --inject ${kind}@100 --firmware $<TARGET_FILE:wmm_qemu>)
    set_tests_properties(pil.firmware_detects_${kind}.${transport} PROPERTIES
      TIMEOUT 60 LABELS "qemu;pil" PASS_REGULAR_EXPRESSION "the firmware reported ${expect}")
  endforeach()
endforeach()

# An image that never speaks the protocol (the smoke test exits at once): a clear error.
add_test(NAME pil.firmware_exits_early
  COMMAND ${_pil_compare} ${_scenarios}/paper-straight.json --duration 1 --firmware $<TARGET_FILE:target_smoke>)
set_tests_properties(pil.firmware_exits_early PROPERTIES
  TIMEOUT 60 LABELS "qemu;pil" PASS_REGULAR_EXPRESSION "QEMU exited with status 0 while the host waited for the firmware's Hello")
add_test(NAME pil.missing_firmware
  COMMAND ${_pil_compare} ${_scenarios}/paper-straight.json --duration 1 --firmware ${CMAKE_BINARY_DIR}/no-such.elf)
set_tests_properties(pil.missing_firmware PROPERTIES
  TIMEOUT 30 LABELS "pil" PASS_REGULAR_EXPRESSION "firmware image '.*no-such.elf' not found")

# The board image boots under QEMU (clock set-up gives up on the unmodelled RCC) and reports
# idle over USART1: no seam tracker, so it must never track or light the torch.
add_test(NAME firmware.board_boots_idle_under_qemu
  COMMAND ${CMAKE_COMMAND} -DQEMU=${WMM_QEMU} -DIMAGE=$<TARGET_FILE:wmm_board>
          -DDUMP=${WMM_HOST_BUILD_DIR}/host_sim/pil/wmm-wire-dump -DOUT=${CMAKE_CURRENT_BINARY_DIR}/board_usart1.bin
          -P ${CMAKE_SOURCE_DIR}/firmware/board_smoke.cmake)
set_tests_properties(firmware.board_boots_idle_under_qemu PROPERTIES TIMEOUT 60 LABELS qemu
  PASS_REGULAR_EXPRESSION "summary: hello 1 configured 1 actuator [1-9][0-9]* status [0-9]+ error 0 boot 0 idle [1-9][0-9]* armed 0 tracking 0 safe_stop 0 fault 0 torch_on 0 decoder_errors 0 lost 0 duplicates 0 log_header 1 log_record [1-9][0-9]*")

# The QEMU image's firmware-side link timeout (kLinkTimeoutPeriods = 500 → 5 s at 10 ms): the
# host goes quiet after 20 ticks; the firmware must fault with cause link.
add_test(NAME firmware.qemu_link_timeout
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/link_timeout.sh ${WMM_QEMU} $<TARGET_FILE:wmm_qemu>
          ${WMM_HOST_BUILD_DIR}/host_sim/pil/wmm-wire-gen ${WMM_HOST_BUILD_DIR}/host_sim/pil/wmm-wire-dump
          ${_scenarios}/paper-straight.json ${CMAKE_CURRENT_BINARY_DIR}/link_timeout)
set_tests_properties(firmware.qemu_link_timeout PROPERTIES TIMEOUT 60 LABELS qemu
  PASS_REGULAR_EXPRESSION "link timeout: fault \\(cause link\\)")

# Neither firmware image pulls in heap, exception or RTTI machinery, or soft-float helpers
# (the core's symbol check, on the linked images; the board's inner wheel loop may use the FPU).
foreach(image wmm_board wmm_board_stub wmm_qemu)
  add_test(NAME firmware.symbols.${image}
    COMMAND bash ${CMAKE_SOURCE_DIR}/tests/target/fixed_symbols.sh --allow-vfp ${CMAKE_NM} ${CMAKE_OBJDUMP}
            $<TARGET_FILE:${image}>)
  set_tests_properties(firmware.symbols.${image} PROPERTIES TIMEOUT 60)
endforeach()

# Flight-recorder log of a PIL run (issue 5): wmm-sim --pil --log writes the log of 6,001 ticks
# the firmware computed; wmm-replay re-runs the host core on it and must match bit for bit.
set(_sim ${WMM_HOST_BUILD_DIR}/host_sim/wmm-sim)
set(_replay ${WMM_HOST_BUILD_DIR}/host_sim/replay/wmm-replay)
foreach(law paper pe)
  add_test(NAME pil.log_replays_bit_identically.${law}
    COMMAND /bin/sh -c "${_sim} run ${_scenarios}/paper-straight.json --out ${CMAKE_CURRENT_BINARY_DIR}/pil-log-${law} --pil --wheel-law ${law} --firmware $<TARGET_FILE:wmm_qemu> --quiet --log ${CMAKE_CURRENT_BINARY_DIR}/pil-${law}.wmmlog > /dev/null && ${_replay} ${CMAKE_CURRENT_BINARY_DIR}/pil-${law}.wmmlog && ${_replay} summary ${CMAKE_CURRENT_BINARY_DIR}/pil-${law}.wmmlog")
  set_tests_properties(pil.log_replays_bit_identically.${law} PROPERTIES TIMEOUT 180 LABELS "qemu;pil;replay"
    PASS_REGULAR_EXPRESSION "PIL run \\(host side\\).*6001 ticks, 17 fields each: outputs match the log bit for bit.*gaps: 0")
endforeach()

# The PIL report: worst tick in µs on stderr, and nothing at all on stderr with --quiet.
set(_expect ${CMAKE_SOURCE_DIR}/tests/cli/expect.sh)
add_test(NAME pil.report_in_microseconds
  COMMAND bash ${_expect} --rc 0 --has "pil: 6001 ticks in .*worst tick [0-9.]+ µs" --has "wrote .*trace.csv"
          -- ${_sim} run ${_scenarios}/paper-straight.json --out ${CMAKE_CURRENT_BINARY_DIR}/pil-report --pil --firmware $<TARGET_FILE:wmm_qemu>)
add_test(NAME pil.quiet_run_prints_nothing_on_stderr
  COMMAND bash ${_expect} --rc 0 --stderr-empty --has "scenario paper-straight, controller pil" --lacks "pil:"
          -- ${_sim} run ${_scenarios}/paper-straight.json --out ${CMAKE_CURRENT_BINARY_DIR}/pil-quiet --pil --firmware $<TARGET_FILE:wmm_qemu> --quiet)
set_tests_properties(pil.report_in_microseconds pil.quiet_run_prints_nothing_on_stderr PROPERTIES TIMEOUT 120 LABELS "qemu;pil")

# The board image's USART1 capture is a flight-recorder log: header + one record per tick.
add_test(NAME firmware.board_capture_is_a_log
  COMMAND ${_replay} summary ${CMAKE_CURRENT_BINARY_DIR}/board_usart1.bin)
set_tests_properties(firmware.board_capture_is_a_log PROPERTIES TIMEOUT 30 LABELS "qemu;replay"
  DEPENDS firmware.board_boots_idle_under_qemu
  PASS_REGULAR_EXPRESSION "source board|board, wheel law.*ticks: [1-9][0-9]*.*gaps: 0")

# The board build's log replays bit for bit (issue 5): wmm_board_stub (the board image with stub
# sensors, firmware/board/stub_sensors.hpp) under QEMU for 5 s, started by a config frame on
# USART1 (the operator path: wmm-wire-gen, 0 sensor frames); its USART1 capture must hold at
# least 500 core ticks, all matching on the host core, and no gaps (~2,000 on this machine).
add_test(NAME firmware.board_stub_log_replays_bit_identically
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/board_stub_replay.sh ${WMM_QEMU} $<TARGET_FILE:wmm_board_stub>
          ${WMM_HOST_BUILD_DIR}/host_sim/pil/wmm-wire-gen ${_replay} ${_scenarios}/paper-straight.json
          ${CMAKE_CURRENT_BINARY_DIR}/board_stub 5 500)
set_tests_properties(firmware.board_stub_log_replays_bit_identically PROPERTIES TIMEOUT 60 LABELS "qemu;replay"
  FIXTURES_SETUP board_stub_log
  PASS_REGULAR_EXPRESSION "build \"wmm_stub [^\"]*\", board.*board stub log: [0-9]+ core ticks replay bit for bit, 0 gaps")

# The same capture with one LSB of θ̇_d2 changed at tick 300 (tests/replay/tamper.py, CRC
# recomputed): the replay must name that tick and field and fail.
add_test(NAME firmware.board_stub_tampered_log_fails
  COMMAND /bin/sh -c "/usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/replay/tamper.py ${CMAKE_CURRENT_BINARY_DIR}/board_stub/capture.wmmlog ${CMAKE_CURRENT_BINARY_DIR}/board_stub/tampered.wmmlog 300 49 && ${_replay} ${CMAKE_CURRENT_BINARY_DIR}/board_stub/tampered.wmmlog; echo rc=$?")
set_tests_properties(firmware.board_stub_tampered_log_fails PROPERTIES TIMEOUT 30 LABELS "qemu;replay"
  FIXTURES_REQUIRED board_stub_log
  PASS_REGULAR_EXPRESSION "MISMATCH: first diverging tick 300 \\(record at byte offset [0-9]+\\), fields: theta2_dot.*1 of [0-9]+ ticks differ.*rc=1")

# Fault runs (docs/faults.md): the image under QEMU reaches the same states, on the same ticks,
# with the same set-points and reports, as its lockstep node in-process (the fault table's sitl).
set(_wmm_sim ${WMM_HOST_BUILD_DIR}/host_sim/wmm-sim)
foreach(case "seam-lost" "encoder-stuck" "servo-stuck" "bad-reference" "platform-blocked"
             "frame-drop;paper-straight" "frame-corrupt;paper-straight")
  list(GET case 0 name)
  list(LENGTH case n)
  if(n EQUAL 2)
    list(GET case 1 base)
    set(_args ${_scenarios}/${base}.json --faults ${_scenarios}/faults/${name}.faults.json)
  else()
    set(_args ${_scenarios}/faults/${name}.json)
  endif()
  add_test(NAME pil.faults.${name}
    COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/pil_fault_compare.sh ${_wmm_sim} $<TARGET_FILE:wmm_qemu>
            ${CMAKE_CURRENT_BINARY_DIR}/pil-faults/${name} ${_args})
  set_tests_properties(pil.faults.${name} PROPERTIES
    TIMEOUT 120 LABELS "qemu;pil" PASS_REGULAR_EXPRESSION "SITL and PIL identical: final state (safe_stop|fault)")
endforeach()
