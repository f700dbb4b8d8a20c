# Host tests of the wire format and the HAL backends (board backend on fake register blocks).
file(GLOB hal_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(hal_tests ${hal_test_sources})
target_link_libraries(hal_tests PRIVATE wmm_hal wmm_wire GTest::gtest_main)
wmm_strict(hal_tests)
gtest_discover_tests(hal_tests TEST_PREFIX hal. DISCOVERY_TIMEOUT 30)
