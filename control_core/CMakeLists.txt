# control_core: arithmetic only. Built for host and ARM; warnings are errors.
file(GLOB core_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wmm_core STATIC ${core_sources})
target_include_directories(wmm_core PUBLIC include)
wmm_strict(wmm_core)
target_compile_options(wmm_core PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti>)
