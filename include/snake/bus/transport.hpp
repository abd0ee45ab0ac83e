#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace snake {

/// What a transport call achieved.
enum class TransportStatus {
  Ok,
  Timeout,       ///< fewer bytes than asked arrived before the deadline (not an error by itself)
  Disconnected,  ///< the device is gone (EOF, EIO, ENXIO): a bus fault; re-open to recover
  Error,         ///< any other failure of the device
};

const char* transport_status_name(TransportStatus status);

/// A byte pipe to a half-duplex servo bus: a serial port, a pseudo-terminal or an in-process
/// loopback. Implementations live at the edges (serial/ for real devices); the Dynamixel bus only
/// sees this. Not thread-safe: the control thread owns it.
class Transport {
 public:
  virtual ~Transport() = default;

  /// Sends every byte of `bytes`, or reports why not.
  virtual TransportStatus write(std::span<const std::uint8_t> bytes) = 0;

  /// Waits up to `timeout` for bytes to arrive, then stores what has arrived (at most
  /// buffer.size()) without waiting for more; `received` is how many. Returns Timeout with
  /// received = 0 when nothing came. Never spins: it waits in the OS (poll). Callers loop until
  /// they have the reply they expect or their own deadline passes.
  virtual TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                               std::size_t& received) = 0;

  /// Discards bytes already received and not read (stale replies from an earlier transaction).
  virtual void discard_input() = 0;

  /// Line rate in bits per second, for sizing reply timeouts.
  virtual int baud() const = 0;

  /// What the operator sees, e.g. "/dev/ttyUSB0 at 1000000 baud".
  virtual std::string describe() const = 0;
};

}  // namespace snake
