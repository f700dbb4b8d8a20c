# Simulator suite: scenario loader, seam, plant, double reference, runner/CLI, fixed vs double.
set(sim_tests test_scenario.cpp test_seam.cpp test_plant.cpp test_double_controller.cpp test_runner.cpp
  test_models.cpp test_sweep.cpp test_robot.cpp test_fixed_vs_double.cpp)
add_executable(sim_tests ${sim_tests})
target_link_libraries(sim_tests PRIVATE wmm_sim wmm_wire GTest::gtest_main wmm_warnings)
target_compile_definitions(sim_tests PRIVATE
  WMM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios"
  WMM_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  WMM_SIM_EXE="$<TARGET_FILE:wmm-sim>"
  WMM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(sim_tests wmm-sim)
# The core's replay program (tests/core), if built: SIL words must equal a replay of the record.
if(TARGET core_replay)
  target_compile_definitions(sim_tests PRIVATE WMM_CORE_REPLAY_EXE="$<TARGET_FILE:core_replay>")
  add_dependencies(sim_tests core_replay)
endif()
gtest_discover_tests(sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 30)
# A run that fails midway (full disk, SIGKILL) leaves the earlier complete outputs as they were.
if(TARGET wmm-replay)
  add_test(NAME sim.no_partial_outputs
    COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/no_partial_outputs.sh $<TARGET_FILE:wmm-sim> $<TARGET_FILE:wmm-replay>
            ${CMAKE_SOURCE_DIR}/scenarios ${CMAKE_CURRENT_BINARY_DIR}/tmp/no_partial_outputs)
  set_tests_properties(sim.no_partial_outputs PROPERTIES TIMEOUT 120
    PASS_REGULAR_EXPRESSION "no partial outputs: 4 failed runs, every earlier output intact")
endif()
