// The emulator's pseudo-terminal and the link a console opens as its port.
#pragma once

#include <memory>
#include <string>

namespace snake::servo_sim {

/// The emulator's "USB adapter": a pseudo-terminal whose slave the console opens as its serial
/// port, while the emulator plays the servos on the master.
///
/// The emulator keeps a descriptor to the slave open for the pair's whole life: without it the
/// master reports hang-up (POLLHUP, EIO) whenever no console has the slave open, before the first
/// one and between a console's close and re-open, and a poll loop on it would spin. That
/// descriptor is never read, so every byte the servos send goes to the console.
class PseudoTerminal {
 public:
  /// A new pair with its slave in raw mode (no echo, no line editing, 8 bits), or nullptr with
  /// `error` saying why.
  static std::unique_ptr<PseudoTerminal> open(std::string& error);

  ~PseudoTerminal();
  PseudoTerminal(const PseudoTerminal&) = delete;
  PseudoTerminal& operator=(const PseudoTerminal&) = delete;

  /// Non-blocking; the servos' end of the wire.
  int master_fd() const { return master_; }
  /// "/dev/pts/N", what the link points to.
  const std::string& slave_path() const { return slave_path_; }

  /// Clears the slave's exclusive mode (TIOCEXCL) when the console that set it is gone without
  /// clearing it (killed). Exclusive mode belongs to the tty, which outlives a console because
  /// the emulator holds the slave; left set, it would refuse every later console (EBUSY). A
  /// console that is alive holds flock on the slave, so exclusive mode with the lock free means
  /// its owner died. Returns true when it cleared it.
  bool release_abandoned_exclusive();

 private:
  explicit PseudoTerminal(int master) : master_(master) {}

  int master_ = -1;
  int slave_ = -1;
  std::string slave_path_;
};

/// Points `link` at `target`, replacing an existing symbolic link atomically (a console that
/// resolves `link` meanwhile sees the old target or the new one, never nothing). Refuses to
/// replace anything that is not a symbolic link. False with `error` on failure.
bool make_link(const std::string& target, const std::string& link, std::string& error);

/// Removes `link` if it still points at `target` (another emulator may have taken it over).
void remove_link(const std::string& link, const std::string& target);

}  // namespace snake::servo_sim
