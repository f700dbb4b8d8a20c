# Host tests of the fixed-point control tick (GoogleTest) and the replay program of the
# bit-identity test (the ARM build of the same source is in tests/target/core.cmake).
add_executable(core_tests
  laws_test.cpp jacobian_test.cpp envelope_test.cpp pe_test.cpp robustness_test.cpp config_test.cpp
  controller_test.cpp)
target_include_directories(core_tests PRIVATE ${CMAKE_SOURCE_DIR}/host_sim/include)
target_link_libraries(core_tests PRIVATE wmm_core wmm_warnings GTest::gtest_main)
gtest_discover_tests(core_tests TEST_PREFIX core.)
