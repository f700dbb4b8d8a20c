# Simulator suite: scenario loader, seam, plant, double reference, runner/CLI, fixed vs double.
set(sim_tests test_scenario.cpp test_seam.cpp test_plant.cpp test_double_controller.cpp test_runner.cpp
  test_models.cpp test_sweep.cpp)
if(WMM_SIM_FIXED)
  list(APPEND sim_tests test_fixed_vs_double.cpp)
endif()
add_executable(sim_tests ${sim_tests})
target_link_libraries(sim_tests PRIVATE wmm_sim GTest::gtest_main wmm_warnings)
target_compile_definitions(sim_tests PRIVATE
  WMM_SCENARIO_DIR="${CMAKE_SOURCE_DIR}/scenarios"
  WMM_SIM_EXE="$<TARGET_FILE:wmm-sim>"
  WMM_TEST_TMP="${CMAKE_CURRENT_BINARY_DIR}/tmp")
add_dependencies(sim_tests wmm-sim)
# The core's replay program (tests/core), if built: SIL words must equal a replay of the record.
if(TARGET core_replay)
  target_compile_definitions(sim_tests PRIVATE WMM_CORE_REPLAY_EXE="$<TARGET_FILE:core_replay>")
  add_dependencies(sim_tests core_replay)
endif()
gtest_discover_tests(sim_tests TEST_PREFIX "sim." DISCOVERY_TIMEOUT 30)
