# Host side of the PIL link: how the host checks the firmware's frames (no QEMU needed).
if(NOT TARGET wmm_pil)
  return()
endif()
add_executable(pil_tests firmware_frames_test.cpp three_loops_test.cpp)
target_link_libraries(pil_tests PRIVATE wmm_pil GTest::gtest_main)
wmm_strict(pil_tests)
gtest_discover_tests(pil_tests TEST_PREFIX pil. DISCOVERY_TIMEOUT 30)
