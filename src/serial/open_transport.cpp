// Opens the transport a port name asks for (libserialport or termios), with an exclusive lock.
#include "snake/serial/open_transport.hpp"

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string_view>
#include <utility>

#include <libserialport.h>
#include <sys/stat.h>

#include "posix_port.hpp"
#include "snake/serial/serial_port_transport.hpp"
#include "snake/serial/termios_transport.hpp"

namespace snake {

namespace {

bool libserialport_knows(const std::string& device) {
  sp_port* port = nullptr;
  const bool known = sp_get_port_by_name(device.c_str(), &port) == SP_OK;
  if (port != nullptr) sp_free_port(port);
  return known;
}

}  // namespace

TransportKind choose_transport_kind(const std::string& path, const std::string& sysfs_root) {
  std::unique_ptr<char, decltype(&std::free)> real(::realpath(path.c_str(), nullptr), &std::free);
  if (!real) return TransportKind::None;
  const std::string device = real.get();
  if (std::string_view(device).starts_with("/dev/pts/")) return TransportKind::Termios;

  if (serial_detail::is_pty_slave(device)) return TransportKind::Termios;
  struct stat st {};
  // Not a character device: only termios can say clearly what is wrong with it.
  if (::stat(device.c_str(), &st) != 0 || !S_ISCHR(st.st_mode)) return TransportKind::Termios;
  // Virtual ttys (ptys mounted elsewhere, tty0, consoles) have no device behind them.
  const std::filesystem::path name = std::filesystem::path(device).filename();
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::path(sysfs_root) / "class/tty" / name / "device",
                               ec)) {
    return TransportKind::Termios;
  }
  return libserialport_knows(device) ? TransportKind::SerialPort : TransportKind::Termios;
}

OpenResult<Transport> open_transport(const std::string& path, int baud) {
  switch (choose_transport_kind(path)) {
    case TransportKind::None: {
      struct stat st {};
      const int err = ::stat(path.c_str(), &st) != 0 ? errno : ENOENT;
      return OpenResult<Transport>::failure(serial_detail::open_error_from_errno(path, err));
    }
    case TransportKind::Termios:
      return TermiosTransport::open(path, baud).as<Transport>();
    case TransportKind::SerialPort:
      break;
  }
  auto serial = SerialPortTransport::open(path, baud);
  if (serial || serial.error.kind != OpenErrorKind::NotSerial) {
    return std::move(serial).as<Transport>();
  }
  // A tty that libserialport lists but cannot drive (no modem-line ioctls, as on some USB
  // gadget serial ports) is usually fine with plain termios.
  auto termios = TermiosTransport::open(path, baud);
  if (termios) return std::move(termios).as<Transport>();
  return std::move(serial).as<Transport>();
}

}  // namespace snake
