# Host tests of the firmware's portable logic: supervisor, tick monitor, wheel PI, control app.
file(GLOB fw_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(firmware_tests ${fw_test_sources})
target_link_libraries(firmware_tests PRIVATE wmm_fw wmm_wire GTest::gtest_main)
wmm_strict(firmware_tests)
gtest_discover_tests(firmware_tests TEST_PREFIX firmware. DISCOVERY_TIMEOUT 30)

# The build-id header generator: writes the revision, and leaves the file alone when unchanged.
add_test(NAME firmware.build_rev_rewrites_only_on_change
  COMMAND ${CMAKE_COMMAND} -DSCRIPT=${CMAKE_SOURCE_DIR}/firmware/build_rev.cmake -DSRC=${CMAKE_SOURCE_DIR}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/build_rev_test/wmm_build_rev.h -P ${CMAKE_CURRENT_SOURCE_DIR}/build_rev_test.cmake)
