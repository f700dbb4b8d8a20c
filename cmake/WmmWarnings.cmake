# Strict warnings for our own code; wmm_strict() also turns them into errors.
add_library(wmm_warnings INTERFACE)
target_compile_options(wmm_warnings INTERFACE
  -Wall -Wextra -Wconversion -Wsign-conversion -Wshadow -Wdouble-promotion -Wpedantic)

function(wmm_strict target)
  target_link_libraries(${target} PRIVATE wmm_warnings)
  target_compile_options(${target} PRIVATE -Werror)
endfunction()
