# Static analysis (clang-tidy, cppcheck) of control_core, wire, hal and firmware; tools/lint runs it.
# Host build: control_core, firmware/src and the wire, hal and firmware headers, through headers.cpp,
# compiled here (never linked) so that it is in compile_commands.json with the flags of the code
# that uses them. The m4 build: the sources only it compiles (firmware/rt, the board and QEMU
# images' main.cpp), from its own compile_commands.json, so that CI lints them whenever it builds m4.
option(WMM_LINT "clang-tidy and cppcheck tests (lint.*)" ON)
set(_lint ${CMAKE_SOURCE_DIR}/tools/lint)
set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/bad/bad.cpp)
# The lint's tests on this build: clean, and able to fail (bad.cpp, linted with the flags of
# tests/lint/headers.cpp or, in the ARM build, of firmware/qemu/main.cpp). The two main tests use
# both cores (-j2 inside), so ctest -j2 runs each alone.
function(wmm_lint_tests prefix)
  add_test(NAME lint.${prefix}clang_tidy COMMAND ${_lint} clang-tidy ${CMAKE_BINARY_DIR})
  add_test(NAME lint.${prefix}cppcheck COMMAND ${_lint} cppcheck ${CMAKE_BINARY_DIR})
  add_test(NAME lint.${prefix}clang_tidy_rejects_bad_code COMMAND ${_lint} clang-tidy ${CMAKE_BINARY_DIR} --file ${_bad})
  add_test(NAME lint.${prefix}cppcheck_rejects_bad_code COMMAND ${_lint} cppcheck ${CMAKE_BINARY_DIR} --file ${_bad})
  set_tests_properties(lint.${prefix}clang_tidy lint.${prefix}cppcheck PROPERTIES LABELS lint PROCESSORS 2 TIMEOUT 300)
  # A finding by name, and the non-zero exit the script reports it with.
  set_tests_properties(lint.${prefix}clang_tidy_rejects_bad_code PROPERTIES LABELS lint TIMEOUT 120
    PASS_REGULAR_EXPRESSION "bugprone-use-after-move.*lint: clang-tidy found problems")
  set_tests_properties(lint.${prefix}cppcheck_rejects_bad_code PROPERTIES LABELS lint TIMEOUT 120
    PASS_REGULAR_EXPRESSION "arrayIndexOutOfBounds.*lint: cppcheck found problems")
endfunction()

if(NOT WMM_TARGET STREQUAL "host")
  if(WMM_LINT)
    wmm_lint_tests(arm_)
  endif()
  return()
endif()

add_library(wmm_lint_headers OBJECT headers.cpp)
target_link_libraries(wmm_lint_headers PRIVATE wmm_fw wmm_wire)
wmm_strict(wmm_lint_headers)

# WMM_LINT=OFF skips the tests (the host-san preset: the same sources, linted once in host).
if(WMM_LINT)
  wmm_lint_tests("")
endif()
