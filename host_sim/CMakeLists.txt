# Host simulator: plant, scenarios, reference controller, wmm-sim (issue 3).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_library(wmm_sim STATIC
  src/scenario.cpp src/seam.cpp src/plant.cpp src/double_controller.cpp src/runner.cpp
  src/backends.cpp src/cli_hooks.cpp src/core_config.cpp src/models.cpp src/progress.cpp src/sweep.cpp
  src/sweep_cli.cpp src/sweep_merge.cpp src/json_check.cpp src/robot.cpp src/fixed_backend.cpp src/input_record.cpp)
target_include_directories(wmm_sim PUBLIC include)
# wmm_wheel_loop: the firmware's inner wheel PI drives the wheel motor model. wmm_fw: the board
# scheduler's period and the watchdog timeout a robot file is checked against (robot.cpp) and the
# supervisor's state names in the run summary (runner.cpp).
target_link_libraries(wmm_sim PUBLIC wmm_core wmm_wire wmm_wheel_loop wmm_fw Eigen3::Eigen nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
target_link_libraries(wmm_sim PRIVATE wmm_warnings)

add_executable(wmm-sim src/main.cpp)
target_link_libraries(wmm-sim PRIVATE wmm_sim wmm_warnings)

# Flight-recorder logs and wmm-replay (issue 5); wmm-sim --log writes them.
add_subdirectory(replay)
add_subdirectory(station)
target_link_libraries(wmm-sim PRIVATE wmm_replay)
# The git revision in the log header's build id (as the firmware images do).
set(_rev_h ${CMAKE_CURRENT_BINARY_DIR}/generated/wmm_build_rev.h)
add_custom_target(wmm_sim_build_rev
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${_rev_h}
          -P ${CMAKE_SOURCE_DIR}/firmware/build_rev.cmake
  BYPRODUCTS ${_rev_h} COMMENT "wmm-sim build id: git revision" VERBATIM)
add_dependencies(wmm-sim wmm_sim_build_rev)
target_include_directories(wmm-sim PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# The paper scenario's recorded controller inputs, for the ARM bit-identity test
# (point WMM_CORE_REPLAY_INPUTS of the m3/m4 presets at this file).
set(paper_replay ${CMAKE_CURRENT_BINARY_DIR}/paper-straight.replay.bin)
add_custom_command(OUTPUT ${paper_replay}
  COMMAND wmm-sim run ${CMAKE_SOURCE_DIR}/scenarios/paper-straight.json --out ${CMAKE_CURRENT_BINARY_DIR}/paper-straight
          --controller fixed --quiet --record-inputs ${paper_replay} > ${CMAKE_CURRENT_BINARY_DIR}/paper-straight.txt
  DEPENDS wmm-sim ${CMAKE_SOURCE_DIR}/scenarios/paper-straight.json
  COMMENT "Recording the paper scenario's controller inputs")
add_custom_target(wmm_sim_paper_replay ALL DEPENDS ${paper_replay})

# Processor-in-the-loop bridge, its own folder and owner (issue 4).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pil/CMakeLists.txt)
  add_subdirectory(pil)
endif()
