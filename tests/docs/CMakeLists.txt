# The repository is self-contained (no file refers to a path outside it) and the documents name
# only paths that exist; and the check reports bad references, by file:line, in a scratch tree.
add_test(NAME docs.references COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_references.py ${CMAKE_SOURCE_DIR})
add_test(NAME docs.references_reports_bad_ones
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_references.py --self-test ${CMAKE_CURRENT_BINARY_DIR}/self_test)
set_tests_properties(docs.references docs.references_reports_bad_ones PROPERTIES LABELS docs TIMEOUT 60)
set_tests_properties(docs.references_reports_bad_ones PROPERTIES
  PASS_REGULAR_EXPRESSION "self-test: all [0-9]+ bad references reported, nothing else")

# The figures README.md and docs/ quote: docs.figures reruns the commands behind every deterministic
# one (tools/check-doc-figures; the sweeps use both cores) and fails on any that differs;
# docs.figures_detect_edits shows the check fails on a figure edited by hand and on one not found.
option(WMM_DOC_FIGURES "docs.* tests: the figures quoted in README.md and docs/" ON)
if(NOT WMM_DOC_FIGURES OR NOT TARGET wmm-sim OR NOT TARGET fixed_tests)
  return()
endif()
set(_check ${CMAKE_SOURCE_DIR}/tools/check-doc-figures)
add_test(NAME docs.figures
  COMMAND ${_check} --sim $<TARGET_FILE:wmm-sim> --fixed-tests $<TARGET_FILE:fixed_tests> --jobs 2)
set_tests_properties(docs.figures PROPERTIES LABELS docs PROCESSORS 2 TIMEOUT 600
  PASS_REGULAR_EXPRESSION "check-doc-figures: every figure matches")
add_test(NAME docs.figures_detect_edits
  COMMAND /bin/sh ${CMAKE_CURRENT_SOURCE_DIR}/check_detects_edits.sh ${_check} ${CMAKE_SOURCE_DIR}
          $<TARGET_FILE:wmm-sim> $<TARGET_FILE:fixed_tests> ${CMAKE_CURRENT_BINARY_DIR}/tmp)
set_tests_properties(docs.figures_detect_edits PROPERTIES LABELS docs TIMEOUT 120
  PASS_REGULAR_EXPRESSION "check-doc-figures detects: an edited figure, a figure not found")
