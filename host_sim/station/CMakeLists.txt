# wmm-station (issue 14): the operator station for the board's USART1 link, on the project's
# wire codec (wire/, the wmm_wire library) and the robot/scenario loaders.
add_executable(wmm-station src/main.cpp src/commands.cpp src/board_link.cpp src/serial_port.cpp)
target_link_libraries(wmm-station PRIVATE wmm_sim wmm_wire wmm_fw wmm_warnings)
