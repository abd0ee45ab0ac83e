// The emulator's pseudo-terminal and the link a console opens as its port.
#include "pseudo_terminal.hpp"

#include <array>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <system_error>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <termios.h>
#include <unistd.h>

namespace snake::servo_sim {

namespace {

std::string errno_text(const std::string& what, int err) {
  return what + ": " + std::generic_category().message(err);
}

}  // namespace

std::unique_ptr<PseudoTerminal> PseudoTerminal::open(std::string& error) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0) {
    error = errno_text("cannot create a pseudo-terminal (posix_openpt)", errno);
    return nullptr;
  }
  std::unique_ptr<PseudoTerminal> pty(new PseudoTerminal(master));
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0) {
    error = errno_text("cannot unlock the pseudo-terminal", errno);
    return nullptr;
  }
  std::array<char, 128> name{};
  if (const int err = ::ptsname_r(master, name.data(), name.size()); err != 0) {
    error = errno_text("cannot name the pseudo-terminal (ptsname)", err);
    return nullptr;
  }
  pty->slave_path_ = name.data();
  // A reply that nobody reads must never stall the servos: writes that do not fit are dropped.
  const int flags = ::fcntl(master, F_GETFL);
  if (flags < 0 || ::fcntl(master, F_SETFL, flags | O_NONBLOCK) != 0) {
    error = errno_text("cannot make the pseudo-terminal non-blocking", errno);
    return nullptr;
  }
  pty->slave_ = ::open(pty->slave_path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (pty->slave_ < 0) {
    error = errno_text("cannot open " + pty->slave_path_, errno);
    return nullptr;
  }
  // Raw before anyone can see the link: with the default echo on, the servos' replies would
  // come straight back to them as if the console had sent them.
  termios tio{};
  if (::tcgetattr(pty->slave_, &tio) != 0) {
    error = errno_text("cannot read the settings of " + pty->slave_path_, errno);
    return nullptr;
  }
  ::cfmakeraw(&tio);
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  if (::tcsetattr(pty->slave_, TCSANOW, &tio) != 0) {
    error = errno_text("cannot make " + pty->slave_path_ + " raw", errno);
    return nullptr;
  }
  return pty;
}

PseudoTerminal::~PseudoTerminal() {
  if (slave_ >= 0) ::close(slave_);
  if (master_ >= 0) ::close(master_);
}

bool PseudoTerminal::release_abandoned_exclusive() {
  int exclusive = 0;
  if (::ioctl(slave_, TIOCGEXCL, &exclusive) != 0 || exclusive == 0) return false;
  // Held for a few microseconds, and only while exclusive mode already refuses new opens.
  if (::flock(slave_, LOCK_EX | LOCK_NB) != 0) return false;
  (void)::ioctl(slave_, TIOCNXCL);
  (void)::flock(slave_, LOCK_UN);
  return true;
}

bool make_link(const std::string& target, const std::string& link, std::string& error) {
  struct stat st {};
  if (::lstat(link.c_str(), &st) == 0 && !S_ISLNK(st.st_mode)) {
    error = link + " exists and is not a symbolic link: not replacing it";
    return false;
  }
  const std::string tmp = link + ".tmp";
  (void)::unlink(tmp.c_str());
  if (::symlink(target.c_str(), tmp.c_str()) != 0) {
    error = errno_text("cannot create the link " + tmp, errno);
    return false;
  }
  if (::rename(tmp.c_str(), link.c_str()) != 0) {
    error = errno_text("cannot rename " + tmp + " to " + link, errno);
    (void)::unlink(tmp.c_str());
    return false;
  }
  return true;
}

void remove_link(const std::string& link, const std::string& target) {
  std::array<char, PATH_MAX> buffer{};
  const ssize_t n = ::readlink(link.c_str(), buffer.data(), buffer.size() - 1);
  if (n <= 0) return;
  if (std::string(buffer.data(), static_cast<std::size_t>(n)) == target)
    (void)::unlink(link.c_str());
}

}  // namespace snake::servo_sim
