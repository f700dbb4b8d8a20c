# Target fragment of the wmm/fixed suite (included by tests/target/CMakeLists.txt).

# 1. The core library must not use floating point, heap, exceptions or RTTI.
if(NOT CMAKE_OBJDUMP)
  find_program(CMAKE_OBJDUMP arm-none-eabi-objdump REQUIRED)
endif()
set(fixed_symbols ${CMAKE_CURRENT_LIST_DIR}/fixed_symbols.sh)
add_test(NAME target.fixed_symbols
  COMMAND bash ${fixed_symbols} ${CMAKE_NM} ${CMAKE_OBJDUMP} $<TARGET_FILE:wmm_core>)
set_tests_properties(target.fixed_symbols PROPERTIES TIMEOUT 60)

# ...and the check can fail: on a deliberately bad library it must exit 1 and name each kind.
add_library(fixed_symbols_bad STATIC ${CMAKE_CURRENT_LIST_DIR}/fixed_bad_object.cpp)
set(bad_kinds "__aeabi_d|__aeabi_i2f|__aeabi_d2iz|malloc|_Znwj")
if(WMM_TARGET STREQUAL "m4")
  set(bad_kinds "__aeabi_d|malloc|_Znwj|floating-point instructions")  # floats are VFP code on M4
endif()
add_test(NAME target.fixed_symbols_rejects_bad_object
  COMMAND bash ${fixed_symbols} --expect-reject "${bad_kinds}"
    ${CMAKE_NM} ${CMAKE_OBJDUMP} $<TARGET_FILE:fixed_symbols_bad>)
set_tests_properties(target.fixed_symbols_rejects_bad_object PROPERTIES TIMEOUT 60)

# 2. Bit identity with the host build of the same source (tests/fixed).
add_executable(target_fixed_identity fixed_identity.cpp)
target_link_libraries(target_fixed_identity PRIVATE wmm_core wmm_semihost)
wmm_strict(target_fixed_identity)
wmm_arm_image(target_fixed_identity)
wmm_add_identity_test(NAME target.fixed_identity IMAGE target_fixed_identity
  HOST_EXE tests/fixed/fixed_identity)

# 3. Instructions per call (TIM2 under -icount shift=0); prints a table, passes if it runs.
add_executable(target_fixed_bench fixed_bench.cpp)
target_link_libraries(target_fixed_bench PRIVATE wmm_core wmm_hal wmm_semihost)
wmm_strict(target_fixed_bench)
wmm_arm_image(target_fixed_bench)
wmm_add_qemu_test(NAME target.fixed_bench IMAGE target_fixed_bench TIMEOUT 60)
set_tests_properties(target.fixed_bench PROPERTIES LABELS "qemu;bench" PASS_REGULAR_EXPRESSION "bench done")
