# On-target tests: images run under QEMU netduinoplus2, results via semihosting.
add_executable(target_smoke smoke.cpp)
target_link_libraries(target_smoke PRIVATE wmm_semihost)
wmm_strict(target_smoke)
wmm_arm_image(target_smoke)
wmm_add_qemu_test(NAME target.smoke IMAGE target_smoke TIMEOUT 30)
set_tests_properties(target.smoke PROPERTIES PASS_REGULAR_EXPRESSION "smoke ok")

# Suites add themselves as fragments (one owner each): fixed.cmake, core.cmake, ...
file(GLOB fragments CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${fragments})
  include(${f})
endforeach()
