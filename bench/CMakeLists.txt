# Benchmarks (issue 7): never part of control_core or the firmware images. tools/bench builds
# and runs all of it and prints the tables (docs/benchmarks.md).
set(_paper_recording "${WMM_HOST_BUILD_DIR}/host_sim/paper-straight.replay.bin")
if(WMM_TARGET STREQUAL "host")
  set(_paper_recording "${CMAKE_BINARY_DIR}/host_sim/paper-straight.replay.bin")
  # The host's double reference over a replay file (tests/core/reference.hpp).
  add_executable(bench_reference reference_replay.cpp)
  target_link_libraries(bench_reference PRIVATE wmm_core)
  wmm_strict(bench_reference)
  # Google Benchmark: core ticks/s and SIL ticks/s (not a test).
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_executable(bench_host host_bench.cpp)
    target_compile_definitions(bench_host PRIVATE WMM_BENCH_INPUTS="${_paper_recording}"
                               WMM_BENCH_SCENARIO="${CMAKE_SOURCE_DIR}/scenarios/paper-straight.json")
    target_link_libraries(bench_host PRIVATE wmm_sim benchmark::benchmark)
  else()
    message(STATUS "bench: Google Benchmark not found, no bench_host")
  endif()
else()
  # On-target images: instructions per tick of the fixed core and of the float baselines over
  # the paper recording. M3 (soft float): fixed, double, float; M4F (FPU): fixed, float.
  set(_variants fixed 0 float 2)
  if(WMM_ARM_CPU STREQUAL "m3")
    list(APPEND _variants double 1)
  endif()
  while(_variants)
    list(POP_FRONT _variants name number)
    set(image bench_tick_${name})
    add_executable(${image} tick_bench.cpp)
    target_compile_definitions(${image} PRIVATE WMM_BENCH_VARIANT=${number} WMM_BENCH_INPUTS="${_paper_recording}")
    target_include_directories(${image} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${image} PRIVATE wmm_core wmm_hal wmm_semihost m)
    wmm_arm_image(${image})
    # Runs to the end (both laws over the whole recording); the figures are tools/bench's.
    add_test(NAME bench.tick_${name}
      COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/qemu_to_file.sh ${CMAKE_CURRENT_BINARY_DIR}/${image}.ticks.txt
              ${WMM_QEMU} ${WMM_QEMU_ARGS} -kernel $<TARGET_FILE:${image}>)
    set_tests_properties(bench.tick_${name} PROPERTIES TIMEOUT 300 LABELS "qemu;bench"
      PASS_REGULAR_EXPRESSION "count ${name} pe min [0-9]+ median [0-9]+ max [0-9]+ ticks 6001")
  endwhile()
  # The image's command line (tools/profile-tick, tools/bench --recording): one law, another file,
  # and clear errors for a bad law or a missing file.
  set(_bench_qemu ${WMM_QEMU} -M netduinoplus2 -display none -monitor none -serial null -icount shift=0)
  foreach(_case "pe;arg=law=pe;count fixed pe min;count fixed paper"
                "inputs;arg=inputs=${_paper_recording},arg=law=paper;count fixed paper min.*ticks 6001;count fixed pe"
                "bad_law;arg=law=nope;law= must be paper or pe;count fixed"
                "missing_file;arg=inputs=${CMAKE_CURRENT_BINARY_DIR}/no-such.bin;cannot open .*no-such.bin;count fixed")
    list(GET _case 0 _name)
    list(GET _case 1 _args)
    list(GET _case 2 _pass)
    list(GET _case 3 _fail)
    add_test(NAME bench.tick_fixed_cmdline_${_name}
      COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/qemu_to_file.sh ${CMAKE_CURRENT_BINARY_DIR}/cmdline_${_name}.ticks.txt
              ${_bench_qemu} -semihosting-config enable=on,target=native,${_args} -kernel $<TARGET_FILE:bench_tick_fixed>)
    set_tests_properties(bench.tick_fixed_cmdline_${_name} PROPERTIES LABELS "qemu;bench" TIMEOUT 120
      PASS_REGULAR_EXPRESSION "${_pass}" FAIL_REGULAR_EXPRESSION "${_fail}")
  endforeach()
endif()
