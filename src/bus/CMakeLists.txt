# bus: the ServoBus interface and what sits behind it: the Dynamixel Protocol 2.0 and 1.0 codecs
# and streaming parsers (pure: no I/O, no threads, no clock), the Dynamixel buses over any
# Transport and MultiBus, a robot split over several buses. Devices (serial ports, ptys) live in
# serial/, simulated servos in sim/.
add_library(snake_bus protocol.cpp status_parser.cpp dynamixel_bus.cpp dynamixel_feedback.cpp
                      dynamixel_scan.cpp dynamixel_recovery.cpp dynamixel_inspect.cpp
                      transport.cpp protocol1.cpp protocol1_bus.cpp protocol1_feedback.cpp
                      protocol1_scan.cpp protocol1_inspect.cpp multi_bus.cpp multi_bus_ops.cpp)
# MultiBus runs each bus's cycle on a worker thread of its own.
find_package(Threads REQUIRED)
target_link_libraries(snake_bus PUBLIC snake_core snake_model Threads::Threads PRIVATE snake_warnings)
