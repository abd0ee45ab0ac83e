# serial: Transport implementations for real serial ports (libserialport) and pseudo-terminals
# (termios), port listing and the FTDI latency check. The only code that includes libserialport.h.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSERIALPORT REQUIRED IMPORTED_TARGET libserialport)

add_library(snake_serial
  latency_timer.cpp
  open_transport.cpp
  port_list.cpp
  posix_port.cpp
  serial_port_transport.cpp
  termios2.cpp
  termios_transport.cpp)
target_link_libraries(snake_serial PUBLIC snake_bus PRIVATE PkgConfig::LIBSERIALPORT snake_warnings)
