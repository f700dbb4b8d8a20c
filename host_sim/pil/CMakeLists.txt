# Processor in the loop: the firmware image under QEMU behind the simulator's backend interface.
set(WMM_PIL_FIRMWARE "${CMAKE_SOURCE_DIR}/build/m4/firmware/wmm_qemu.elf" CACHE FILEPATH
    "QEMU firmware image for PIL runs (built by the m4 preset)")

add_library(wmm_pil STATIC src/session.cpp src/backend.cpp src/sitl_backend.cpp src/fault_events.cpp)
target_include_directories(wmm_pil PUBLIC include)
target_link_libraries(wmm_pil PUBLIC wmm_sim wmm_wire wmm_fw)  # wmm_fw: the SITL backend runs the firmware
target_compile_definitions(wmm_pil PRIVATE PIL_DEFAULT_FIRMWARE="${WMM_PIL_FIRMWARE}")
target_link_libraries(wmm_pil PRIVATE wmm_warnings)

if(TARGET wmm-sim AND TARGET CLI11::CLI11)
  target_sources(wmm-sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src/register.cpp)
  target_link_libraries(wmm-sim PRIVATE wmm_pil)
endif()

# SIL and PIL on one scenario, tick by tick (the identity test's driver).
add_executable(wmm-pil-compare src/compare_main.cpp)
target_link_libraries(wmm-pil-compare PRIVATE wmm_pil wmm_warnings)

# Decodes wire-format captures (board telemetry, the board-image smoke test under QEMU).
add_executable(wmm-wire-dump src/wire_dump.cpp)
target_link_libraries(wmm-wire-dump PRIVATE wmm_wire wmm_warnings)

# Writes a host's side of a session (config + sensor frames) to a file (link-timeout test).
add_executable(wmm-wire-gen src/wire_gen.cpp)
target_link_libraries(wmm-wire-gen PRIVATE wmm_sim wmm_wire wmm_warnings)
