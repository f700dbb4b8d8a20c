# control_core: arithmetic only. Built for host and ARM; warnings are errors.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wmm_core STATIC ${core_sources})
target_include_directories(wmm_core PUBLIC include)
wmm_strict(wmm_core)
target_compile_options(wmm_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
# On the Cortex-M the core is built for speed (-O3) even in the MinSizeRel images: on the M3
# the tick takes ~15 % (law paper) to ~20 % (pe) fewer instructions than with -Os, for 4-7 KB
# more flash (docs/benchmarks.md). Integer code only: results stay bit-identical with the host's.
# -mgeneral-regs-only: at -O3 GCC would otherwise move 64-bit words through VFP registers on
# the M4F, which target.fixed_symbols rightly rejects (no floating-point unit use in the core).
if(NOT WMM_TARGET STREQUAL "host")
  target_compile_options(wmm_core PRIVATE -O3 -mgeneral-regs-only)
endif()
