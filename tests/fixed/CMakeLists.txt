# Host suite for wmm/fixed: accuracy against <cmath>, fixed.hpp rounding/saturation, and the
# host half of the bit-identity test (its ARM half is tests/target/fixed.cmake).
add_executable(fixed_tests
  fixed_ops_test.cpp
  sincos_test.cpp
  atan2_test.cpp
  sqrt_reciprocal_test.cpp
  quotient_test.cpp
  bounded_sum_test.cpp
  wrap_angle_test.cpp)
target_link_libraries(fixed_tests PRIVATE wmm_core GTest::gtest_main)
wmm_strict(fixed_tests)
gtest_discover_tests(fixed_tests TEST_PREFIX fixed. DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 60)

# One source for host and ARM: prints raw results of deterministic vectors.
add_executable(fixed_identity ${CMAKE_SOURCE_DIR}/tests/target/fixed_identity.cpp)
target_link_libraries(fixed_identity PRIVATE wmm_core)
target_include_directories(fixed_identity PRIVATE ${CMAKE_SOURCE_DIR}/firmware/rt)  # text_out.hpp
wmm_strict(fixed_identity)
add_test(NAME fixed.identity_runs COMMAND fixed_identity)
set_tests_properties(fixed.identity_runs PROPERTIES PASS_REGULAR_EXPRESSION "end of vectors")
