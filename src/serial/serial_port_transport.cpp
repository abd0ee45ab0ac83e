// The libserialport transport (the only user of libserialport.h).
#include "snake/serial/serial_port_transport.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdlib>
#include <memory>
#include <system_error>
#include <utility>

#include <libserialport.h>
#include <poll.h>
#include <unistd.h>

#include "posix_port.hpp"
#include "termios2.hpp"

namespace snake {

using serial_detail::Clock;
using serial_detail::WaitResult;

namespace {

/// The text for libserialport's last failure (its errno on POSIX).
std::string last_sp_message() {
  return std::generic_category().message(sp_last_error_code());
}

/// Closes and frees whatever part of an open is done, on the failure paths of open().
struct PartialOpen {
  sp_port* port = nullptr;
  bool opened = false;
  int lock_fd = -1;

  /// The transport owns everything now.
  void release() {
    port = nullptr;
    opened = false;
    lock_fd = -1;
  }

  ~PartialOpen() {
    if (opened) sp_close(port);
    if (port != nullptr) sp_free_port(port);
    if (lock_fd >= 0) ::close(lock_fd);
  }
};

}  // namespace

OpenResult<SerialPortTransport> SerialPortTransport::open(const std::string& path, int baud) {
  using Result = OpenResult<SerialPortTransport>;
  if (baud <= 0) {
    return Result::failure(
        {OpenErrorKind::BadSetting, "baud rate must be positive, got " + std::to_string(baud)});
  }
  // libserialport finds the sysfs entry from the name, so it needs /dev/ttyUSB0, not a
  // /dev/serial/by-id link to it.
  std::unique_ptr<char, decltype(&std::free)> real(::realpath(path.c_str(), nullptr), &std::free);
  if (!real) return Result::failure(serial_detail::open_error_from_errno(path, errno));

  PartialOpen partial;
  OpenError error;
  partial.lock_fd = serial_detail::open_locked(path, error);
  if (partial.lock_fd < 0) return Result::failure(std::move(error));

  if (sp_get_port_by_name(real.get(), &partial.port) != SP_OK) {
    return Result::failure(
        {OpenErrorKind::NotSerial,
         path + " is not a serial device libserialport knows (no /sys/class/tty entry)"});
  }
  if (sp_open(partial.port, SP_MODE_READ_WRITE) != SP_OK) {
    const int err = sp_last_error_code();
    if (err == ENOTTY || err == EINVAL) {
      return Result::failure(
          {OpenErrorKind::NotSerial,
           path + " cannot be driven by libserialport (" + last_sp_message() + ")"});
    }
    return Result::failure(serial_detail::open_error_from_errno(path, err));
  }
  partial.opened = true;

  if (sp_set_bits(partial.port, 8) != SP_OK ||
      sp_set_parity(partial.port, SP_PARITY_NONE) != SP_OK ||
      sp_set_stopbits(partial.port, 1) != SP_OK ||
      sp_set_flowcontrol(partial.port, SP_FLOWCONTROL_NONE) != SP_OK) {
    return Result::failure(
        {OpenErrorKind::BadSetting,
         path + " refused 8N1 without flow control (" + last_sp_message() + ")"});
  }
  int fd = -1;
  if (sp_get_port_handle(partial.port, &fd) != SP_OK || fd < 0) {
    return Result::failure(
        {OpenErrorKind::Other, path + ": libserialport gave no file descriptor"});
  }
  // libserialport 0.1.1 knows only the classic Bnnn rates for some builds; termios2 takes any.
  const bool baud_set = sp_set_baudrate(partial.port, baud) == SP_OK
                            ? serial_detail::check_baud(fd, baud) == 0
                            : serial_detail::set_baud(fd, baud) == 0;
  if (!baud_set) {
    return Result::failure(
        {OpenErrorKind::BadSetting, path + " does not support " + std::to_string(baud) + " baud"});
  }
  serial_detail::set_exclusive(fd);
  (void)sp_flush(partial.port, SP_BUF_INPUT);

  auto transport = std::unique_ptr<SerialPortTransport>(
      new SerialPortTransport(path, partial.port, fd, partial.lock_fd, baud));
  partial.release();
  return Result::success(std::move(transport), TransportKind::SerialPort);
}

SerialPortTransport::SerialPortTransport(std::string path, sp_port* port, int fd, int lock_fd,
                                         int baud)
    : path_(std::move(path)), port_(port), fd_(fd), lock_fd_(lock_fd), baud_(baud) {}

SerialPortTransport::~SerialPortTransport() {
  close_port();
}

void SerialPortTransport::close_port() {
  if (port_ != nullptr) {
    serial_detail::clear_exclusive(fd_);
    sp_close(port_);
    sp_free_port(port_);
    port_ = nullptr;
    fd_ = -1;
  }
  if (lock_fd_ >= 0) {
    ::close(lock_fd_);
    lock_fd_ = -1;
  }
}

std::string SerialPortTransport::describe() const {
  return path_ + " at " + std::to_string(baud_) + " baud";
}

TransportStatus SerialPortTransport::disconnected(std::string why) {
  last_error_ = path_ + ": " + std::move(why);
  close_port();
  return TransportStatus::Disconnected;
}

TransportStatus SerialPortTransport::fail(const char* what) {
  const int err = sp_last_error_code();
  const std::string text = std::string(what) + ": " + last_sp_message();
  if (serial_detail::is_disconnect_errno(err)) return disconnected(text);
  last_error_ = path_ + ": " + text;
  return TransportStatus::Error;
}

TransportStatus SerialPortTransport::write(std::span<const std::uint8_t> bytes) {
  if (port_ == nullptr) return TransportStatus::Disconnected;
  if (bytes.empty()) return TransportStatus::Ok;
  // sp_blocking_write takes whole milliseconds and treats 0 as "wait forever": round up.
  const auto budget = serial_detail::write_budget(bytes.size(), baud_);
  const auto timeout_ms = static_cast<unsigned>((budget.count() + 999) / 1000);
  const sp_return n =
      sp_blocking_write(port_, bytes.data(), bytes.size(), std::max(1U, timeout_ms));
  if (n < 0) {
    if (n == SP_ERR_FAIL) return fail("write");
    last_error_ = path_ + ": write: libserialport error " + std::to_string(static_cast<int>(n));
    return TransportStatus::Error;
  }
  if (static_cast<std::size_t>(n) < bytes.size()) {
    last_error_ = path_ + ": write stalled with " +
                  std::to_string(bytes.size() - static_cast<std::size_t>(n)) + " of " +
                  std::to_string(bytes.size()) + " bytes unsent";
    return TransportStatus::Timeout;
  }
  return TransportStatus::Ok;
}

TransportStatus SerialPortTransport::read(std::span<std::uint8_t> buffer,
                                          std::chrono::microseconds timeout,
                                          std::size_t& received) {
  received = 0;
  if (port_ == nullptr) return TransportStatus::Disconnected;
  const auto deadline = Clock::now() + std::max(timeout, std::chrono::microseconds::zero());
  int err = 0;
  switch (serial_detail::wait_for(fd_, POLLIN, deadline, err)) {
    case WaitResult::Ready:
      break;
    case WaitResult::Timeout:
      return TransportStatus::Timeout;
    case WaitResult::Hangup:
      return disconnected("hung up");
    case WaitResult::Failed:
      last_error_ = path_ + ": " + serial_detail::errno_text("poll", err);
      return TransportStatus::Error;
  }
  if (buffer.empty()) return TransportStatus::Ok;
  // A hung-up tty fails TIOCINQ with EIO, which is how an unplugged adapter shows up here.
  const sp_return waiting = sp_input_waiting(port_);
  if (waiting < 0) return waiting == SP_ERR_FAIL ? fail("input_waiting") : TransportStatus::Error;
  const std::size_t want =
      waiting > 0 ? std::min(buffer.size(), static_cast<std::size_t>(waiting)) : buffer.size();
  const sp_return n = sp_nonblocking_read(port_, buffer.data(), want);
  if (n < 0) {
    if (n == SP_ERR_FAIL && sp_last_error_code() == EINTR) return TransportStatus::Timeout;
    return n == SP_ERR_FAIL ? fail("read") : TransportStatus::Error;
  }
  // sp_nonblocking_read reports end of file as 0 bytes; poll has just said there is data, so
  // 0 here means the device hung up.
  if (n == 0) return disconnected("end of file");
  received = static_cast<std::size_t>(n);
  return TransportStatus::Ok;
}

void SerialPortTransport::discard_input() {
  if (port_ == nullptr) return;
  (void)sp_flush(port_, SP_BUF_INPUT);
  std::array<std::uint8_t, 256> scratch{};
  for (int i = 0; i < 64; ++i) {
    if (sp_nonblocking_read(port_, scratch.data(), scratch.size()) <= 0) break;
  }
}

}  // namespace snake
