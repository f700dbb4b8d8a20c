# Host tests of the firmware's portable logic: supervisor, tick monitor, wheel PI, control app.
file(GLOB fw_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(firmware_tests ${fw_test_sources})
target_link_libraries(firmware_tests PRIVATE wmm_fw GTest::gtest_main)
wmm_strict(firmware_tests)
gtest_discover_tests(firmware_tests TEST_PREFIX firmware. DISCOVERY_TIMEOUT 30)
