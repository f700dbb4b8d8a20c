# tools/sweep-slurm (docs/sweeps.md): without Slurm (dry run, bad input), and on a live single-node
# Slurm that tools/local-slurm starts (as root, with Debian's slurm-wlm and munge; skipped otherwise).
# Only in the host preset: the sanitizer build's wmm-sim adds nothing here that sim.Sweep.* does not test.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  return()
endif()
add_test(NAME slurm.sweep_slurm_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm_cli.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:wmm-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/cli)
set_tests_properties(slurm.sweep_slurm_cli PROPERTIES LABELS slurm TIMEOUT 60
  PASS_REGULAR_EXPRESSION "sweep-slurm --dry-run and bad input: as documented")
add_test(NAME slurm.sweep_array_job
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_slurm.sh ${CMAKE_SOURCE_DIR} $<TARGET_FILE:wmm-sim>
          ${CMAKE_CURRENT_BINARY_DIR}/work)
# 77: not root or Slurm missing (the output says which); CTest counts it as skipped.
set_tests_properties(slurm.sweep_array_job PROPERTIES LABELS slurm TIMEOUT 300 PROCESSORS 2 SKIP_RETURN_CODE 77)
