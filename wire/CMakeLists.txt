# The wire protocol: message layouts, COBS framing, CRC, sequence checks, flight-recorder log
# records and the board limits sent in the Config frame. Header-only, on wmm_core alone; the
# firmware, the hal's link backends and every host program that speaks to the board link it.
add_library(wmm_wire INTERFACE)
target_include_directories(wmm_wire INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(wmm_wire INTERFACE wmm_core)
