# Hardware abstraction: role interfaces, board backend, link backends (users of wmm_wire), fakes.
# Role interfaces and backends (header-only templates: no virtual calls in the tick).
add_library(wmm_hal INTERFACE)
target_include_directories(wmm_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmm_hal INTERFACE wmm_wire wmm_core)
