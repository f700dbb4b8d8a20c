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
