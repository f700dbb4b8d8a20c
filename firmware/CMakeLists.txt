# Firmware: portable application logic (built for host tests too) and, on ARM, the start-up
# runtime and the two images.
# The inner wheel-speed PI (wheel_loop/, header-only): the board's wheel loop and the simulator's
# wheel models (wmm_sim) run the same header.
add_library(wmm_wheel_loop INTERFACE)
target_include_directories(wmm_wheel_loop INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/wheel_loop/include)
target_link_libraries(wmm_wheel_loop INTERFACE wmm_hal)

add_library(wmm_fw STATIC src/supervisor.cpp)
target_include_directories(wmm_fw PUBLIC include)
target_link_libraries(wmm_fw PUBLIC wmm_wheel_loop wmm_hal wmm_wire wmm_core)
wmm_strict(wmm_fw)

if(WMM_TARGET STREQUAL "host")
  return()
endif()

# Start-up and runtime shared by every ARM image (firmware, on-target tests, benchmarks).
add_library(wmm_rt STATIC rt/startup.cpp)
target_include_directories(wmm_rt PUBLIC rt)
wmm_strict(wmm_rt)
# Start-up calls main(), which ISO C++ forbids and every embedded start-up does.
set_source_files_properties(rt/startup.cpp PROPERTIES COMPILE_OPTIONS -Wno-pedantic)

# Semihosting console/files/exit for QEMU images; an OBJECT library so that its strong
# wmm_rt_exit always replaces the weak one of the start-up code.
add_library(wmm_semihost OBJECT rt/semihosting.cpp)
target_include_directories(wmm_semihost PUBLIC rt)
wmm_strict(wmm_semihost)

# The board is a Cortex-M4F; m3 builds the core and its tests only.
if(NOT WMM_ARM_CPU STREQUAL "m4")
  return()
endif()

# The git revision in the build id is read at build time: wmm_build_rev runs on every build and
# rewrites generated/wmm_build_rev.h only when the revision changed (firmware/build_rev.cmake).
set(WMM_BUILD_REV_H ${CMAKE_CURRENT_BINARY_DIR}/generated/wmm_build_rev.h)
add_custom_target(wmm_build_rev
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DVERSION=${PROJECT_VERSION} -DOUT=${WMM_BUILD_REV_H}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/build_rev.cmake
  BYPRODUCTS ${WMM_BUILD_REV_H}
  COMMENT "Build id: git revision"
  VERBATIM)

# No function of the images may use more than this many bytes of stack (-Wstack-usage, an
# error under wmm_strict); the largest today is the board's main at 560.
set(WMM_FRAME_BOUND 1024)

# wmm_firmware_image(name [ID_NAME id] sources...) - an image with size report (flash, static
# RAM, stack). ID_NAME: the image name in the build id, when `name` would not leave room for the
# revision in its 24 characters ("<id> <version> <rev>", fw::build_id()).
function(wmm_firmware_image name)
  cmake_parse_arguments(PARSE_ARGV 1 img "" "ID_NAME" "")
  if(NOT img_ID_NAME)
    set(img_ID_NAME ${name})
  endif()
  add_executable(${name} ${img_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE wmm_fw wmm_wire)
  target_compile_definitions(${name} PRIVATE "WMM_IMAGE_NAME=\"${img_ID_NAME}\"")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
  add_dependencies(${name} wmm_build_rev)
  target_compile_options(${name} PRIVATE -fstack-usage -fcallgraph-info=su -Wstack-usage=${WMM_FRAME_BOUND})
  wmm_strict(${name})
  wmm_arm_image(${name})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/size_report.py
      --elf $<TARGET_FILE:${name}> --nm ${CMAKE_NM} --size ${CMAKE_SIZE}
      --su-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/${name}.dir
      --su-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/wmm_fw.dir
      --su-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/wmm_semihost.dir
      --su-dir ${CMAKE_CURRENT_BINARY_DIR}/CMakeFiles/wmm_rt.dir
      --su-dir ${CMAKE_BINARY_DIR}/control_core/CMakeFiles/wmm_core.dir
      --out $<TARGET_FILE_DIR:${name}>/${name}.sizes.txt --max-stack 8192  # _min_stack_size of the linker script
    VERBATIM)
endfunction()

# Stack figures need the call graph of everything the images run.
foreach(t wmm_fw wmm_core wmm_rt wmm_semihost)
  target_compile_options(${t} PRIVATE -fstack-usage -fcallgraph-info=su -Wstack-usage=${WMM_FRAME_BOUND})
endforeach()

wmm_firmware_image(wmm_qemu qemu/main.cpp)
target_link_libraries(wmm_qemu PRIVATE wmm_semihost)
wmm_firmware_image(wmm_board board/main.cpp)
# The board image with stub sensors and actuators for QEMU (board/stub_sensors.hpp): it tracks,
# so its USART1 capture is a flight-recorder log with core ticks to replay. Never flashed
# (tools/flash refuses it); build id "wmm_stub <version> <rev>".
wmm_firmware_image(wmm_board_stub ID_NAME wmm_stub board/main.cpp)
target_compile_definitions(wmm_board_stub PRIVATE WMM_BOARD_STUB_SENSORS)
