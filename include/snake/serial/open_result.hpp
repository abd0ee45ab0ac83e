#pragma once

#include <memory>
#include <string>
#include <utility>

namespace snake {

/// Why a serial port or pseudo-terminal could not be opened. The bus uses the kind to decide
/// whether re-trying makes sense (NotFound while an adapter is unplugged) and the message is shown
/// to the operator as is.
enum class OpenErrorKind {
  None,
  NotFound,          ///< no such path (or a link to a pseudo-terminal that is gone)
  PermissionDenied,  ///< the user may not open the device
  InUse,             ///< another program holds the port (lock or exclusive mode)
  NotSerial,         ///< the path is not a terminal (a regular file, a directory, ...)
  BadSetting,        ///< the device refused the requested line settings (baud rate)
  Other,
};

struct OpenError {
  OpenErrorKind kind = OpenErrorKind::None;
  std::string message;  ///< one line, names the path and says what to do about it
};

/// Which implementation is behind an opened Transport.
enum class TransportKind {
  None,
  Termios,     ///< TermiosTransport: pseudo-terminals and ttys that libserialport does not know
  SerialPort,  ///< SerialPortTransport: real serial devices through libserialport
};

/// An opened transport, or why there is none. `transport` is null exactly when `error.kind` is
/// not None.
template <class T>
struct OpenResult {
  std::unique_ptr<T> transport;
  TransportKind kind = TransportKind::None;
  OpenError error;

  explicit operator bool() const { return transport != nullptr; }

  static OpenResult success(std::unique_ptr<T> t, TransportKind k) {
    OpenResult r;
    r.transport = std::move(t);
    r.kind = k;
    return r;
  }
  static OpenResult failure(OpenError e) {
    OpenResult r;
    r.error = std::move(e);
    return r;
  }

  /// The same result seen through a base class (OpenResult<Transport> from a concrete one).
  template <class U>
  OpenResult<U> as() && {
    OpenResult<U> r;
    r.transport = std::move(transport);
    r.kind = kind;
    r.error = std::move(error);
    return r;
  }
};

}  // namespace snake
