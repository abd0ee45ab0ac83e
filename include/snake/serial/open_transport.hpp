#pragma once

#include <string>

#include "snake/bus/transport.hpp"
#include "snake/serial/open_result.hpp"

namespace snake {

/// Which implementation open_transport() uses for `path`, decided without opening it:
/// Termios for pseudo-terminals (a path under /dev/pts, a pty slave major number, or a tty with
/// no SYSFS_ROOT/class/tty/<name>/device entry) and for anything libserialport does not know;
/// SerialPort for real serial devices. None when `path` does not resolve (missing, dangling link).
/// Symlinks are followed, so /dev/serial/by-id/... and an emulator's --link work.
TransportKind choose_transport_kind(const std::string& path,
                                    const std::string& sysfs_root = "/sys");

/// Opens the servo bus at `path` and `baud` with the implementation choose_transport_kind()
/// picks (falling back to termios when libserialport refuses a tty it cannot drive). Errors carry
/// an operator message: "... does not exist; snake-console --list-ports lists the serial ports",
/// the dialout-group fix for permission denied, "... is in use by another program (...)".
///
/// Re-plug: the bus calls this again after a Disconnected. Nothing is cached, so the path is
/// resolved anew each time: a pseudo-terminal that went away and came back behind the same
/// symlink, or an adapter back under its /dev/serial/by-id name, is found. Any thread may call it.
OpenResult<Transport> open_transport(const std::string& path, int baud);

}  // namespace snake
