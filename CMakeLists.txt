cmake_minimum_required(VERSION 3.25)
project(wmm VERSION 0.1.0 LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(WmmWarnings)

enable_testing()

# WMM_TARGET is "host" or an ARM core ("m3", "m4"); the toolchain file sets it for ARM.
if(NOT DEFINED WMM_TARGET)
  set(WMM_TARGET host)
endif()
message(STATUS "wmm: building for ${WMM_TARGET}")

add_subdirectory(control_core)
add_subdirectory(wire)  # the wire protocol, before hal and firmware that use it

if(WMM_TARGET STREQUAL "host")
  find_package(GTest REQUIRED)
  add_subdirectory(hal)
  add_subdirectory(firmware)  # its portable logic only, for tests/firmware
  add_subdirectory(host_sim)
  add_subdirectory(tests)
  add_subdirectory(bench)
else()
  include(WmmTarget)
  add_subdirectory(firmware)
  add_subdirectory(hal)
  add_subdirectory(tests)
  add_subdirectory(bench)
endif()
