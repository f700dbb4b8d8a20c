# Helpers for ARM images: link with our start-up and linker script, emit .bin/.hex/.map and a
# size report, and register QEMU (netduinoplus2) runs as CTest tests.
find_program(WMM_QEMU qemu-system-arm REQUIRED)
set(WMM_LINKER_SCRIPT ${CMAKE_SOURCE_DIR}/firmware/rt/netduinoplus2.ld CACHE FILEPATH "")

# wmm_arm_image(target) - make `target` (an add_executable) a bootable image with outputs.
function(wmm_arm_image target)
  target_link_libraries(${target} PRIVATE wmm_rt)
  target_link_options(${target} PRIVATE
    -T${WMM_LINKER_SCRIPT} -nostartfiles
    -Wl,-Map=$<TARGET_FILE:${target}>.map -Wl,--print-memory-usage)
  set_target_properties(${target} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${WMM_LINKER_SCRIPT})
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${target}> $<TARGET_FILE_DIR:${target}>/${target}.bin
    COMMAND ${CMAKE_OBJCOPY} -O ihex $<TARGET_FILE:${target}> $<TARGET_FILE_DIR:${target}>/${target}.hex
    COMMAND ${CMAKE_SIZE} -A -d $<TARGET_FILE:${target}> > $<TARGET_FILE_DIR:${target}>/${target}.size.txt
    VERBATIM)
endfunction()

# QEMU command line for running an image with semihosting (stdout, exit code).
# -icount shift=0 makes TIM2 advance one count per instruction: benchmarks rely on it.
set(WMM_QEMU_ARGS -M netduinoplus2 -display none -monitor none -serial null
    -semihosting-config enable=on,target=native -icount shift=0 CACHE STRING "")

# wmm_add_qemu_test(NAME name IMAGE target [ARGS ...]) - run an image under QEMU as a CTest test;
# the image reports pass/fail through the semihosting exit code.
function(wmm_add_qemu_test)
  cmake_parse_arguments(Q "" "NAME;IMAGE;TIMEOUT" "" ${ARGN})
  if(NOT Q_TIMEOUT)
    set(Q_TIMEOUT 300)
  endif()
  add_test(NAME ${Q_NAME}
    COMMAND ${WMM_QEMU} ${WMM_QEMU_ARGS} -kernel $<TARGET_FILE:${Q_IMAGE}>)
  set_tests_properties(${Q_NAME} PROPERTIES TIMEOUT ${Q_TIMEOUT} LABELS qemu)
endfunction()

# wmm_add_identity_test(NAME n IMAGE target HOST_EXE name [HOST_ARGS ...])
# The ARM image and the host program (built by the host preset, found in WMM_HOST_BUILD_DIR)
# must print identical output. HOST_EXE is a path relative to WMM_HOST_BUILD_DIR.
set(WMM_HOST_BUILD_DIR "${CMAKE_SOURCE_DIR}/build/host" CACHE PATH "host preset build folder")
function(wmm_add_identity_test)
  cmake_parse_arguments(I "" "NAME;IMAGE;HOST_EXE" "HOST_ARGS" ${ARGN})
  string(REPLACE ";" "\\;" qemu_args "${WMM_QEMU_ARGS}")
  string(REPLACE ";" "\\;" host_args "${I_HOST_ARGS}")
  add_test(NAME ${I_NAME}
    COMMAND ${CMAKE_COMMAND}
      -DHOST_EXE=${WMM_HOST_BUILD_DIR}/${I_HOST_EXE} -DHOST_ARGS=${host_args}
      -DQEMU=${WMM_QEMU} -DQEMU_ARGS=${qemu_args} -DIMAGE=$<TARGET_FILE:${I_IMAGE}>
      -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/identity -DNAME=${I_NAME}
      -P ${CMAKE_SOURCE_DIR}/cmake/CompareOutputs.cmake)
  set_tests_properties(${I_NAME} PROPERTIES TIMEOUT 1200 LABELS "qemu;identity")
endfunction()
