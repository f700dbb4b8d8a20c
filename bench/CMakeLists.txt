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
  if(benchmark_FOUND AND WMM_SIM_FIXED)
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
    wmm_add_qemu_test(NAME bench.tick_${name} IMAGE ${image} TIMEOUT 300)
    set_tests_properties(bench.tick_${name} PROPERTIES LABELS "qemu;bench"
      PASS_REGULAR_EXPRESSION "count ${name} pe min [0-9]+ median [0-9]+ max [0-9]+ ticks 6001")
  endwhile()
endif()
