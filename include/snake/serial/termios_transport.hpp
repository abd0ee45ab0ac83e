#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "snake/bus/transport.hpp"
#include "snake/serial/open_result.hpp"

namespace snake {

/// A Transport over a POSIX terminal device through termios: pseudo-terminals (the servo
/// emulator, socat), symlinks to them (the emulator's --link PATH), and ttys that libserialport
/// does not know. Raw 8N1, no flow control, any baud rate (termios2/BOTHER); on a pseudo-terminal
/// the rate changes nothing on the wire but is kept for sizing timeouts.
///
/// The port is held exclusively: flock(LOCK_EX) against other consoles (root included) and
/// TIOCEXCL against other programs, both released when the transport is destroyed.
///
/// Once a call has returned Disconnected, the fd is closed (so a re-plugged adapter can come back
/// under its old name) and every later call returns Disconnected at once. Recovery is a new
/// open_transport() on the same path; the path is resolved again then, so a pseudo-terminal that
/// went away and came back behind the same symlink is found.
///
/// Not thread-safe: the control thread owns it.
class TermiosTransport final : public Transport {
 public:
  /// Opens `path` at `baud` bits per second. Any thread may call it.
  static OpenResult<TermiosTransport> open(const std::string& path, int baud);

  ~TermiosTransport() override;
  TermiosTransport(const TermiosTransport&) = delete;
  TermiosTransport& operator=(const TermiosTransport&) = delete;

  TransportStatus write(std::span<const std::uint8_t> bytes) override;
  TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                       std::size_t& received) override;
  void discard_input() override;
  int baud() const override { return baud_; }
  /// "PATH at N baud", with PATH as given to open().
  std::string describe() const override;

  /// False once a call has returned Disconnected.
  bool connected() const { return fd_ >= 0; }
  /// What went wrong in the last call that returned Disconnected or Error; empty before.
  const std::string& last_error() const { return last_error_; }

 private:
  TermiosTransport(std::string path, int fd, int baud);
  TransportStatus fail(int err, const char* what);
  TransportStatus disconnected(std::string why);

  std::string path_;
  int fd_;
  int baud_;
  std::string last_error_;
};

}  // namespace snake
