# Core on the target: the replay program (tests/target/core_replay.cpp) built as an ARM image per
# wheel law; its printed raw outputs must equal those of the host build (tests/core/core_replay)
# on the same replay file, tick for tick (bit identity).
set(WMM_CORE_REPLAY_INPUTS "${WMM_HOST_BUILD_DIR}/tests/core/core_replay_inputs.bin" CACHE FILEPATH
    "Replay file (docs/core.md) for the core identity tests; default: the synthetic one the host build writes")

foreach(law paper pe)
  set(image target_core_replay_${law})
  add_executable(${image} ${CMAKE_CURRENT_LIST_DIR}/core_replay.cpp)
  target_compile_definitions(${image} PRIVATE
    WMM_REPLAY_INPUTS="${WMM_CORE_REPLAY_INPUTS}" WMM_REPLAY_LAW="${law}")
  target_link_libraries(${image} PRIVATE wmm_core wmm_semihost)
  wmm_strict(${image})
  wmm_arm_image(${image})
  wmm_add_identity_test(NAME target.core_replay_${law} IMAGE ${image}
    HOST_EXE tests/core/core_replay HOST_ARGS ${WMM_CORE_REPLAY_INPUTS} ${law})
endforeach()

# Instructions per step() (printed; label bench, passes when it runs to the end).
add_executable(target_core_bench ${CMAKE_CURRENT_LIST_DIR}/core_bench.cpp)
target_link_libraries(target_core_bench PRIVATE wmm_core wmm_semihost)
wmm_strict(target_core_bench)
wmm_arm_image(target_core_bench)
wmm_add_qemu_test(NAME target.core_bench IMAGE target_core_bench TIMEOUT 60)
set_tests_properties(target.core_bench PROPERTIES LABELS "qemu;bench" PASS_REGULAR_EXPRESSION "stack used")
