// The emulator: simulated servos answering on a pseudo-terminal at the wire's pace.
#pragma once

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <signal.h>

#include "pseudo_terminal.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/sim/servo_chain.hpp"

namespace snake::servo_sim {

/// Where the emulator is found and when its adapter is pulled out.
struct EmulatorOptions {
  /// The symbolic link consoles open (`--port PATH`); it points at the current pseudo-terminal.
  std::string link_path;
  /// Seconds after start at which the adapter is unplugged; nothing: never.
  std::optional<double> unplug_after_s;
  /// How long it stays unplugged before a new pseudo-terminal comes up behind the same link.
  double unplug_for_s = 2.0;
  /// The servos' physics runs at least this often without traffic (thermal model, profiles).
  double advance_period_s = 0.01;
  /// How often a killed console's exclusive mode is looked for (PseudoTerminal).
  double exclusive_check_period_s = 0.5;
  /// Benchmarks: where to log every Goal Position SYNC_WRITE received, one line each (receive
  /// time, CLOCK_MONOTONIC nanoseconds, then the goal ticks in packet order), flushed per line.
  /// Empty: no log.
  std::string sync_write_log;
  /// Where to log each servo's Torque Enable: one line per servo when serving starts, then one
  /// per change (seconds since start, id, 0 or 1), flushed per line, so that a test sees whether
  /// the servos kept their torque across console runs. Empty: no log.
  std::string torque_log;
};

/// What the emulator has done, for its closing line.
struct EmulatorCounters {
  std::uint64_t bytes_in = 0;
  std::uint64_t bytes_out = 0;
  std::uint64_t bytes_dropped = 0;  ///< replies nobody read (the pseudo-terminal was full)
  std::uint64_t unplugs = 0;
};

/// Serves a SimulatedServoChain on a pseudo-terminal, in real time: the servo emulator behind
/// `snake-servo-sim`. Single-threaded: one ppoll loop over the master.
///
/// The wire is modelled, not slept: bytes that reach the master at wall time t are taken to start
/// on the wire at t (or when the previous ones finish, the line being busy) and to end 10 bits per
/// byte later; the chain gets them stamped with that end time and schedules its replies from it
/// (Return Delay Time, reply length). Each reply is written to the master, whole, when its last
/// byte would be through the wire. Times are seconds on the steady clock since construction,
/// which is the chain's clock too (its start_s must be 0).
class ServoEmulator {
 public:
  ServoEmulator(sim::SimulatedServoChain& chain, EmulatorOptions options);
  /// Removes the link.
  ~ServoEmulator();
  ServoEmulator(const ServoEmulator&) = delete;
  ServoEmulator& operator=(const ServoEmulator&) = delete;

  /// Opens the SYNC_WRITE and torque logs when they are asked for. False with `error`.
  bool open_log(std::string& error);
  /// Plugs the adapter in: a new pseudo-terminal, linked at the link path. False with `error`.
  bool plug(std::string& error);
  /// The current pseudo-terminal's slave ("/dev/pts/N"), empty while unplugged.
  std::string slave_path() const { return pty_ ? pty_->slave_path() : std::string(); }

  /// Serves until `stop` becomes non-zero (a signal handler sets it). Signals are expected to be
  /// blocked outside the wait; `wait_mask` is the mask during it (ppoll), so a signal can only
  /// arrive there and is never missed between the check and the wait. Returns 0, or 1 after an
  /// error it printed.
  int serve(const volatile std::sig_atomic_t& stop, const sigset_t& wait_mask);

  const EmulatorCounters& counters() const { return counters_; }
  /// Seconds since construction.
  double now_s() const;

 private:
  void unplug();
  bool receive();
  void log_sync_writes(std::span<const std::uint8_t> bytes, std::int64_t received_ns);
  /// A line for every servo whose Torque Enable differs from the last one logged.
  void log_torque(double now_s);
  void send_due(double now_s);

  sim::SimulatedServoChain& chain_;
  EmulatorOptions options_;
  std::chrono::steady_clock::time_point start_;
  std::unique_ptr<PseudoTerminal> pty_;
  std::string linked_target_;  ///< what the link points at, for removing only our own
  double rx_line_free_s_ = 0.0;
  double timer_lateness_s_ = 0.0;  ///< how late timed wake-ups come, on average
  std::optional<double> unplug_at_s_;
  std::optional<double> replug_at_s_;
  std::vector<std::uint8_t> rx_;
  std::vector<std::uint8_t> tx_;
  EmulatorCounters counters_;
  std::FILE* sync_write_log_ = nullptr;
  std::unique_ptr<dxl2::StatusParser> log_parser_;
  std::FILE* torque_log_ = nullptr;
  std::vector<int> logged_torque_;  ///< per servo of the chain, -1 before the first line
};

}  // namespace snake::servo_sim
