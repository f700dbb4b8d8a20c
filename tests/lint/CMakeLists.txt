# Static analysis (clang-tidy, cppcheck) of control_core, hal and firmware; tools/lint runs it.
# The hal and firmware headers are linted through headers.cpp, compiled here (never linked) so
# that it is in compile_commands.json with the flags of the code that uses them.
add_library(wmm_lint_headers OBJECT headers.cpp)
target_link_libraries(wmm_lint_headers PRIVATE wmm_fw)
target_include_directories(wmm_lint_headers PRIVATE ${CMAKE_SOURCE_DIR}/firmware/rt)
wmm_strict(wmm_lint_headers)

# The lint itself (tools/lint): clean on the three components, and able to fail. Each of the
# two main tests uses both cores (-j2 inside), so ctest -j2 runs it alone. WMM_LINT=OFF skips
# them (the host-san preset: the same sources, linted once in host).
option(WMM_LINT "clang-tidy and cppcheck tests (lint.*)" ON)
if(NOT WMM_LINT)
  return()
endif()
set(_lint ${CMAKE_SOURCE_DIR}/tools/lint)
set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/bad/bad.cpp)
add_test(NAME lint.clang_tidy COMMAND ${_lint} clang-tidy ${CMAKE_BINARY_DIR})
add_test(NAME lint.cppcheck COMMAND ${_lint} cppcheck ${CMAKE_BINARY_DIR})
add_test(NAME lint.clang_tidy_rejects_bad_code COMMAND ${_lint} clang-tidy ${CMAKE_BINARY_DIR} --file ${_bad})
add_test(NAME lint.cppcheck_rejects_bad_code COMMAND ${_lint} cppcheck ${CMAKE_BINARY_DIR} --file ${_bad})
set_tests_properties(lint.clang_tidy lint.cppcheck PROPERTIES LABELS lint PROCESSORS 2 TIMEOUT 300)
# A finding by name, and the non-zero exit the script reports it with.
set_tests_properties(lint.clang_tidy_rejects_bad_code PROPERTIES LABELS lint TIMEOUT 120
  PASS_REGULAR_EXPRESSION "bugprone-use-after-move.*lint: clang-tidy found problems")
set_tests_properties(lint.cppcheck_rejects_bad_code PROPERTIES LABELS lint TIMEOUT 120
  PASS_REGULAR_EXPRESSION "arrayIndexOutOfBounds.*lint: cppcheck found problems")
