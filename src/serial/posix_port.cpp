// A POSIX serial file descriptor: open, lock, read with a deadline, write.
#include "posix_port.hpp"

#include <cerrno>
#include <climits>
#include <ctime>
#include <system_error>

#include <fcntl.h>
#include <grp.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

namespace snake::serial_detail {

namespace {

// linux/major.h: UNIX98_PTY_SLAVE_MAJOR and its 7 successors; 3 is the legacy BSD pty slaves.
constexpr unsigned kUnix98PtySlaveMajorFirst = 136;
constexpr unsigned kUnix98PtySlaveMajorLast = 143;
constexpr unsigned kBsdPtySlaveMajor = 3;

constexpr auto kWriteSlack = std::chrono::milliseconds(50);
constexpr const char* kListHint = "snake-console --list-ports lists the serial ports";

/// The group that may open `path` ("dialout" on Debian, "uucp" on Arch), for the permission hint.
std::string device_group(const struct stat& st) {
  if (st.st_gid != 0) {
    if (const group* g = ::getgrgid(st.st_gid); g != nullptr && g->gr_name != nullptr) {
      return g->gr_name;
    }
  }
  return "dialout";
}

OpenError permission_error(const std::string& path) {
  struct stat st {};
  const bool known = ::stat(path.c_str(), &st) == 0;
  // A pseudo-terminal slave belongs to the user who made it: no group membership helps there.
  if (known && is_pty_slave(path)) {
    return {OpenErrorKind::PermissionDenied,
            "permission denied opening " + path +
                ": this pseudo-terminal belongs to another user; run the servo emulator as the "
                "same user as snake-console"};
  }
  const std::string group = known ? device_group(st) : "dialout";
  return {OpenErrorKind::PermissionDenied,
          "permission denied opening " + path + ": add yourself to the " + group +
              " group: sudo usermod -aG " + group + " $USER, then log in again"};
}

}  // namespace

bool is_pty_slave(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned dev_major = major(st.st_rdev);
  return (dev_major >= kUnix98PtySlaveMajorFirst && dev_major <= kUnix98PtySlaveMajorLast) ||
         dev_major == kBsdPtySlaveMajor;
}

bool is_disconnect_errno(int err) {
  return err == EIO || err == ENXIO || err == ENODEV || err == EPIPE;
}

std::string errno_text(const char* what, int err) {
  // generic_category, unlike strerror, is safe to call from several threads.
  return std::string(what) + ": " + std::generic_category().message(err);
}

OpenError in_use_error(const std::string& path, const char* how) {
  return {OpenErrorKind::InUse, path + " is in use by another program (" + how + ")"};
}

OpenError not_found_error(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode)) {
    char target[PATH_MAX];
    const ssize_t n = ::readlink(path.c_str(), target, sizeof target - 1);
    if (n > 0) {
      return {OpenErrorKind::NotFound, path + " does not exist (it links to " +
                                           std::string(target, static_cast<std::size_t>(n)) +
                                           ", which is gone); " + kListHint};
    }
  }
  return {OpenErrorKind::NotFound, path + " does not exist; " + kListHint};
}

OpenError open_error_from_errno(const std::string& path, int err) {
  switch (err) {
    case ENOENT:
    case ENOTDIR:
      return not_found_error(path);
    case EACCES:
    case EPERM:
      return permission_error(path);
    case EBUSY:
      return in_use_error(path, "opened in exclusive mode");
    case ENXIO:
    case ENODEV:
      return {OpenErrorKind::NotFound,
              path + " has no device behind it (unplugged?); " + kListHint};
    case EISDIR:
      return {OpenErrorKind::NotSerial, path + " is a directory, not a serial port"};
    default:
      return {OpenErrorKind::Other, errno_text(("cannot open " + path).c_str(), err)};
  }
}

int open_locked(const std::string& path, OpenError& error) {
  int fd = -1;
  do {
    fd = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  } while (fd < 0 && errno == EINTR);
  if (fd < 0) {
    error = open_error_from_errno(path, errno);
    return -1;
  }
  // flock, unlike TIOCEXCL, also stops a second console running as root, and it goes away by
  // itself when the holder dies. It binds cooperating programs only; TIOCEXCL covers the rest.
  int rc = 0;
  do {
    rc = ::flock(fd, LOCK_EX | LOCK_NB);
  } while (rc != 0 && errno == EINTR);
  if (rc != 0 && errno == EWOULDBLOCK) {
    ::close(fd);
    error = in_use_error(path, "lock held");
    return -1;
  }
  // Any other flock failure (a file system without locks) leaves TIOCEXCL as the only guard;
  // refusing the port for it would lock the operator out of a working adapter.
  return fd;
}

void set_exclusive(int fd) {
  (void)::ioctl(fd, TIOCEXCL);
}

void clear_exclusive(int fd) {
  (void)::ioctl(fd, TIOCNXCL);
}

void release_and_close(int fd) {
  if (fd < 0) return;
  clear_exclusive(fd);
  ::close(fd);
}

WaitResult wait_for(int fd, short events, Clock::time_point deadline, int& err) {
  pollfd pfd{};
  pfd.fd = fd;
  pfd.events = events;
  for (;;) {
    const auto now = Clock::now();
    const auto left = deadline > now
                          ? std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now)
                          : std::chrono::nanoseconds::zero();
    timespec ts{};
    ts.tv_sec = static_cast<std::time_t>(left.count() / 1'000'000'000);
    ts.tv_nsec = static_cast<long>(left.count() % 1'000'000'000);
    pfd.revents = 0;
    const int rc = ::ppoll(&pfd, 1, &ts, nullptr);
    if (rc < 0) {
      if (errno == EINTR) continue;
      err = errno;
      return WaitResult::Failed;
    }
    if (rc == 0) {
      if (Clock::now() >= deadline) return WaitResult::Timeout;
      continue;
    }
    if ((pfd.revents & POLLNVAL) != 0) {
      err = EBADF;
      return WaitResult::Failed;
    }
    // Checked before the requested events: a hung-up tty also reports POLLIN and POLLOUT forever.
    if ((pfd.revents & (POLLHUP | POLLERR)) != 0) return WaitResult::Hangup;
    if ((pfd.revents & events) != 0) return WaitResult::Ready;
  }
}

std::chrono::microseconds write_budget(std::size_t bytes, int baud) {
  const long long rate = baud > 0 ? baud : 9600;
  // 8N1: ten bits per byte.
  const long long wire_us = static_cast<long long>(bytes) * 10LL * 1'000'000LL / rate;
  return std::chrono::microseconds(2 * wire_us) + kWriteSlack;
}

}  // namespace snake::serial_detail
