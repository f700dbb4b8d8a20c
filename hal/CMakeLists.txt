# Hardware abstraction: wire format, role interfaces, board backend, QEMU-link backend, fakes.
# Wire format shared by the firmware, the PIL bridge and log tools; header-only.
add_library(wmm_wire INTERFACE)
target_include_directories(wmm_wire INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmm_wire INTERFACE wmm_core)

# Role interfaces and backends (header-only templates: no virtual calls in the tick).
add_library(wmm_hal INTERFACE)
target_include_directories(wmm_hal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmm_hal INTERFACE wmm_wire)
