// A POSIX serial file descriptor: open, lock, read with a deadline, write.
#pragma once

// Private to src/serial: the POSIX pieces both transports share (opening under an exclusive lock,
// waiting in ppoll, telling "device gone" errnos from others, operator messages).

#include <chrono>
#include <cstddef>
#include <string>

#include "snake/serial/open_result.hpp"

namespace snake::serial_detail {

using Clock = std::chrono::steady_clock;

/// True for the errno values a vanished device produces (unplugged adapter, pty master closed).
bool is_disconnect_errno(int err);

/// True when `path` (after following links) is a pseudo-terminal slave, judged by its device
/// major number: UNIX98 ptys wherever devpts is mounted, and legacy BSD ptys.
bool is_pty_slave(const std::string& path);

/// The operator message for a failed open(2) of `path`.
OpenError open_error_from_errno(const std::string& path, int err);

OpenError in_use_error(const std::string& path, const char* how);

/// `path` does not exist: names the link target when `path` is a dangling symlink (an emulator's
/// --link whose pseudo-terminal is gone).
OpenError not_found_error(const std::string& path);

/// Opens `path` read-write, non-blocking, without making it the controlling terminal, and takes
/// flock(LOCK_EX | LOCK_NB) on it. Returns the fd, or -1 with `error` filled in.
int open_locked(const std::string& path, OpenError& error);

/// TIOCEXCL: further open(2)s of the tty fail with EBUSY (except for CAP_SYS_ADMIN).
void set_exclusive(int fd);

/// TIOCNXCL. Fails harmlessly (EIO) on a device that is already gone.
void clear_exclusive(int fd);

/// clear_exclusive, then close. The exclusive flag belongs to the tty, not to the fd: a
/// pseudo-terminal slave keeps it after its last close as long as the master is open, so without
/// this a re-open by a normal user would fail with EBUSY until the emulator restarts.
void release_and_close(int fd);

enum class WaitResult {
  Ready,    ///< the requested events are possible
  Timeout,  ///< the deadline passed first
  Hangup,   ///< POLLHUP or POLLERR: the device is gone
  Failed,   ///< ppoll itself failed or the fd is invalid; `err` says why
};

/// Waits in ppoll (microsecond resolution) until `fd` reports `events` or `deadline` passes.
/// Restarts after EINTR and after early wake-ups, so a Timeout never comes before the deadline.
WaitResult wait_for(int fd, short events, Clock::time_point deadline, int& err);

/// How long a write of `bytes` at `baud` may take before it counts as stuck: twice the time on
/// the wire plus a fixed slack for USB scheduling, well under the 100 ms bus-write watchdog for
/// Dynamixel-sized packets.
std::chrono::microseconds write_budget(std::size_t bytes, int baud);

/// "what: strerror(err)".
std::string errno_text(const char* what, int err);

}  // namespace snake::serial_detail
