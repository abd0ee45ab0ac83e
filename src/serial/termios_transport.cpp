// The termios transport: a serial device or pseudo-terminal with plain POSIX calls.
#include "snake/serial/termios_transport.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <utility>

#include <poll.h>
#include <unistd.h>

#include "posix_port.hpp"
#include "termios2.hpp"

namespace snake {

using serial_detail::Clock;
using serial_detail::WaitResult;

OpenResult<TermiosTransport> TermiosTransport::open(const std::string& path, int baud) {
  using Result = OpenResult<TermiosTransport>;
  if (baud <= 0) {
    return Result::failure(
        {OpenErrorKind::BadSetting, "baud rate must be positive, got " + std::to_string(baud)});
  }
  OpenError error;
  const int fd = serial_detail::open_locked(path, error);
  if (fd < 0) return Result::failure(std::move(error));

  if (const int err = serial_detail::configure_raw_8n1(fd, baud); err != 0) {
    ::close(fd);
    if (err == ENOTTY) {
      return Result::failure(
          {OpenErrorKind::NotSerial, path + " is not a serial port or terminal"});
    }
    if (err == EINVAL) {
      return Result::failure({OpenErrorKind::BadSetting,
                              path + " does not support " + std::to_string(baud) + " baud"});
    }
    if (serial_detail::is_disconnect_errno(err)) {
      return Result::failure(
          {OpenErrorKind::NotFound, path + " went away while it was being opened"});
    }
    return Result::failure({OpenErrorKind::Other,
                            serial_detail::errno_text(("cannot configure " + path).c_str(), err)});
  }
  serial_detail::set_exclusive(fd);
  // Bytes that arrived before the line was raw were read with the old settings: drop them.
  (void)serial_detail::flush_input(fd);
  return Result::success(std::unique_ptr<TermiosTransport>(new TermiosTransport(path, fd, baud)),
                         TransportKind::Termios);
}

TermiosTransport::TermiosTransport(std::string path, int fd, int baud)
    : path_(std::move(path)), fd_(fd), baud_(baud) {}

TermiosTransport::~TermiosTransport() {
  serial_detail::release_and_close(fd_);
}

std::string TermiosTransport::describe() const {
  return path_ + " at " + std::to_string(baud_) + " baud";
}

TransportStatus TermiosTransport::disconnected(std::string why) {
  last_error_ = path_ + ": " + std::move(why);
  serial_detail::release_and_close(fd_);
  fd_ = -1;
  return TransportStatus::Disconnected;
}

TransportStatus TermiosTransport::fail(int err, const char* what) {
  if (serial_detail::is_disconnect_errno(err))
    return disconnected(serial_detail::errno_text(what, err));
  last_error_ = path_ + ": " + serial_detail::errno_text(what, err);
  return TransportStatus::Error;
}

TransportStatus TermiosTransport::write(std::span<const std::uint8_t> bytes) {
  if (fd_ < 0) return TransportStatus::Disconnected;
  const auto deadline = Clock::now() + serial_detail::write_budget(bytes.size(), baud_);
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) return fail(errno, "write");
    // The kernel's output buffer is full (or write returned 0): wait until it drains.
    int err = 0;
    switch (serial_detail::wait_for(fd_, POLLOUT, deadline, err)) {
      case WaitResult::Ready:
        break;
      case WaitResult::Timeout:
        last_error_ = path_ + ": write stalled with " + std::to_string(bytes.size() - done) +
                      " of " + std::to_string(bytes.size()) + " bytes unsent";
        return TransportStatus::Timeout;
      case WaitResult::Hangup:
        return disconnected("hung up");
      case WaitResult::Failed:
        return fail(err, "poll");
    }
  }
  return TransportStatus::Ok;
}

TransportStatus TermiosTransport::read(std::span<std::uint8_t> buffer,
                                       std::chrono::microseconds timeout, std::size_t& received) {
  received = 0;
  if (fd_ < 0) return TransportStatus::Disconnected;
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
      return fail(err, "poll");
  }
  if (buffer.empty()) return TransportStatus::Ok;
  for (;;) {
    const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
    if (n > 0) {
      received = static_cast<std::size_t>(n);
      return TransportStatus::Ok;
    }
    // With VMIN = 0 an empty read() is normal when there is no data, but poll has just said
    // there is: the only way to read nothing now is a tty that was hung up in between.
    if (n == 0) return disconnected("end of file");
    if (errno == EINTR) continue;
    if (errno == EAGAIN || errno == EWOULDBLOCK) return TransportStatus::Timeout;
    return fail(errno, "read");
  }
}

void TermiosTransport::discard_input() {
  if (fd_ < 0) return;
  (void)serial_detail::flush_input(fd_);
  // On a pseudo-terminal the master's last bytes can still sit in the tty flip buffer, out of
  // tcflush's reach; a read pushes them through. Bounded, so a device that never stops talking
  // cannot keep us here.
  std::array<std::uint8_t, 256> scratch{};
  for (int i = 0; i < 64; ++i) {
    const ssize_t n = ::read(fd_, scratch.data(), scratch.size());
    if (n <= 0) break;
  }
}

}  // namespace snake
