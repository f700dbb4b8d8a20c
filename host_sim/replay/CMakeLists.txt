# Flight-recorder logs (issue 5): log files, replay, wmm-replay.
add_library(wmm_replay STATIC src/log_io.cpp src/replay.cpp src/diff.cpp)
target_include_directories(wmm_replay PUBLIC include)
target_link_libraries(wmm_replay PUBLIC wmm_sim wmm_wire)
target_link_libraries(wmm_replay PRIVATE wmm_warnings)

add_executable(wmm-replay src/main.cpp)
target_link_libraries(wmm-replay PRIVATE wmm_replay wmm_warnings)
target_compile_definitions(wmm-replay PRIVATE WMM_REPLAY_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/tools/replay-plot"
                                              WMM_REPLAY_DIFF_PLOT_SCRIPT="${CMAKE_SOURCE_DIR}/tools/replay-diff-plot")
