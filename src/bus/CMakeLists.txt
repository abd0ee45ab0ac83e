# bus: the ServoBus interface and what sits behind it: the Dynamixel Protocol 2.0 codec and
# streaming parser (pure: no I/O, no threads, no clock) and the Dynamixel bus over any Transport.
# Devices (serial ports, ptys) live in serial/, simulated servos in sim/.
add_library(snake_bus protocol.cpp status_parser.cpp dynamixel_bus.cpp dynamixel_scan.cpp
                      dynamixel_recovery.cpp dynamixel_inspect.cpp transport.cpp
                      protocol1.cpp)
target_link_libraries(snake_bus PUBLIC snake_core snake_model PRIVATE snake_warnings)
