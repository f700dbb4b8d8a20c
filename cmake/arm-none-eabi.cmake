# Toolchain for the board's Cortex-M (Debian's gcc-arm-none-eabi + newlib).
# WMM_ARM_CPU selects the core: m4 (Cortex-M4F, hard float ABI) or m3 (soft float).
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")

if(NOT DEFINED WMM_ARM_CPU)
  set(WMM_ARM_CPU m4)
endif()
set(WMM_TARGET ${WMM_ARM_CPU} CACHE STRING "" FORCE)

if(WMM_ARM_CPU STREQUAL "m4")
  set(WMM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
elseif(WMM_ARM_CPU STREQUAL "m3")
  set(WMM_CPU_FLAGS "-mcpu=cortex-m3 -mthumb -mfloat-abi=soft")
else()
  message(FATAL_ERROR "WMM_ARM_CPU must be m3 or m4, not '${WMM_ARM_CPU}'")
endif()

set(CMAKE_C_FLAGS_INIT "${WMM_CPU_FLAGS} -ffunction-sections -fdata-sections -g")
set(CMAKE_CXX_FLAGS_INIT "${WMM_CPU_FLAGS} -ffunction-sections -fdata-sections -g -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
set(CMAKE_ASM_FLAGS_INIT "${WMM_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${WMM_CPU_FLAGS} -Wl,--gc-sections --specs=nano.specs")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
