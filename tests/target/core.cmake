# Core on the target: the replay program (tests/target/core_replay.cpp) built as an ARM image per
# wheel law; its printed raw outputs must equal those of the host build (tests/core/core_replay)
# on the same replay file, tick for tick (bit identity).
set(WMM_CORE_REPLAY_INPUTS "${WMM_HOST_BUILD_DIR}/tests/core/core_replay_inputs.bin" CACHE FILEPATH
    "Replay file (docs/core.md) for the core identity tests; default: the synthetic one the host build writes")

# Two input sequences: the synthetic one (sweeps the envelope) and the paper scenario's own
# 6,000 ticks recorded by the host simulator (host_sim/CMakeLists.txt, --record-inputs).
set(_paper_recording "${WMM_HOST_BUILD_DIR}/host_sim/paper-straight.replay.bin")
foreach(case "synthetic;${WMM_CORE_REPLAY_INPUTS}" "paper_straight;${_paper_recording}")
  list(GET case 0 source)
  list(GET case 1 file)
  foreach(law paper pe)
    if(source STREQUAL "synthetic")
      set(name core_replay_${law})
    else()
      set(name core_replay_${source}_${law})
    endif()
    set(image target_${name})
    add_executable(${image} ${CMAKE_CURRENT_LIST_DIR}/core_replay.cpp)
    target_compile_definitions(${image} PRIVATE WMM_REPLAY_INPUTS="${file}" WMM_REPLAY_LAW="${law}")
    target_link_libraries(${image} PRIVATE wmm_core wmm_semihost)
    wmm_strict(${image})
    wmm_arm_image(${image})
    wmm_add_identity_test(NAME target.${name} IMAGE ${image}
      HOST_EXE tests/core/core_replay HOST_ARGS ${file} ${law})
  endforeach()
endforeach()

# Instructions per step() (printed; label bench, passes when it runs to the end).
add_executable(target_core_bench ${CMAKE_CURRENT_LIST_DIR}/core_bench.cpp)
target_link_libraries(target_core_bench PRIVATE wmm_core wmm_hal wmm_semihost)
wmm_strict(target_core_bench)
wmm_arm_image(target_core_bench)
wmm_add_qemu_test(NAME target.core_bench IMAGE target_core_bench TIMEOUT 60)
set_tests_properties(target.core_bench PROPERTIES LABELS "qemu;bench" PASS_REGULAR_EXPRESSION "stack used")
