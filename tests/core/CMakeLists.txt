# Host tests of the fixed-point control tick (GoogleTest), and the host side of the replay
# bit-identity test (the ARM build of the same replay source is in tests/target/core.cmake).
add_executable(core_tests
  laws_test.cpp jacobian_test.cpp envelope_test.cpp pe_test.cpp robustness_test.cpp config_test.cpp
  controller_test.cpp record_test.cpp)
target_include_directories(core_tests PRIVATE ${CMAKE_SOURCE_DIR}/host_sim/include)
target_link_libraries(core_tests PRIVATE wmm_core GTest::gtest_main)
wmm_strict(core_tests)
gtest_discover_tests(core_tests TEST_PREFIX core.)

# Replay program (host build of tests/target/core_replay.cpp).
add_executable(core_replay ${CMAKE_SOURCE_DIR}/tests/target/core_replay.cpp)
target_compile_definitions(core_replay PRIVATE WMM_REPLAY_HOST)
target_link_libraries(core_replay PRIVATE wmm_core)
target_include_directories(core_replay PRIVATE ${CMAKE_SOURCE_DIR}/firmware/rt)  # text_out.hpp
wmm_strict(core_replay)

# Synthetic replay file (6,000 ticks), generated at build time; the ARM identity tests read it
# from this build folder unless WMM_CORE_REPLAY_INPUTS (ARM presets) points elsewhere.
add_executable(core_make_replay_inputs make_replay_inputs.cpp)
target_include_directories(core_make_replay_inputs PRIVATE ${CMAKE_SOURCE_DIR}/host_sim/include)
target_link_libraries(core_make_replay_inputs PRIVATE wmm_core)
wmm_strict(core_make_replay_inputs)
set(core_replay_inputs ${CMAKE_CURRENT_BINARY_DIR}/core_replay_inputs.bin)
add_custom_command(OUTPUT ${core_replay_inputs}
  COMMAND core_make_replay_inputs ${core_replay_inputs} 6000
  DEPENDS core_make_replay_inputs VERBATIM)
add_custom_target(core_replay_inputs ALL DEPENDS ${core_replay_inputs})

foreach(law paper pe)
  add_test(NAME core.replay.${law} COMMAND core_replay ${core_replay_inputs} ${law})
  set_tests_properties(core.replay.${law} PROPERTIES
    PASS_REGULAR_EXPRESSION "end ticks 6000 saturations 0 ")
endforeach()
add_test(NAME core.replay.rejects_missing_file COMMAND core_replay ${CMAKE_CURRENT_BINARY_DIR}/no-such-file.bin)
set_tests_properties(core.replay.rejects_missing_file PROPERTIES WILL_FAIL TRUE)
