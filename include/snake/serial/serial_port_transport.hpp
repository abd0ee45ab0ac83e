#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "snake/bus/transport.hpp"
#include "snake/serial/open_result.hpp"

struct sp_port;  // libserialport's handle; its header stays inside src/serial

namespace snake {

/// A Transport over a real serial device (/dev/ttyUSBn, /dev/ttyACMn, /dev/serial/by-id/...)
/// through libserialport: 8N1, no flow control, the requested baud rate (through termios2 when
/// libserialport cannot set it).
///
/// Held exclusively like TermiosTransport: flock(LOCK_EX) is taken on the device before
/// libserialport configures it (so a refused second console never changes the line settings
/// under the first), then TIOCEXCL on libserialport's fd.
///
/// Waiting uses ppoll on libserialport's fd rather than sp_wait: sp_wait counts in whole
/// milliseconds (0 meaning "forever") and does not say whether the device hung up.
///
/// After Disconnected the port is closed at once and every later call returns Disconnected
/// without touching the device; recovery is a new open_transport(). Not thread-safe: the control
/// thread owns it.
class SerialPortTransport final : public Transport {
 public:
  /// Opens `path` at `baud` bits per second. Fails on pseudo-terminals (libserialport needs a
  /// /sys/class/tty/<name>/device entry and the modem-line ioctls). Any thread may call it.
  static OpenResult<SerialPortTransport> open(const std::string& path, int baud);

  ~SerialPortTransport() override;
  SerialPortTransport(const SerialPortTransport&) = delete;
  SerialPortTransport& operator=(const SerialPortTransport&) = delete;

  TransportStatus write(std::span<const std::uint8_t> bytes) override;
  TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                       std::size_t& received) override;
  void discard_input() override;
  int baud() const override { return baud_; }
  /// "PATH at N baud", with PATH as given to open().
  std::string describe() const override;

  /// False once a call has returned Disconnected.
  bool connected() const { return port_ != nullptr; }
  /// What went wrong in the last call that returned Disconnected or Error; empty before.
  const std::string& last_error() const { return last_error_; }

 private:
  SerialPortTransport(std::string path, sp_port* port, int fd, int lock_fd, int baud);
  TransportStatus fail(const char* what);
  TransportStatus disconnected(std::string why);
  void close_port();

  std::string path_;
  sp_port* port_;
  int fd_;       ///< libserialport's fd, for ppoll; owned by port_
  int lock_fd_;  ///< our own fd on the device, holding the flock
  int baud_;
  std::string last_error_;
};

}  // namespace snake
