#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "snake/core/world_sample.hpp"

namespace snake {

/// The last known state of one servo, in the program's units: joint angles in degrees (zero
/// offset and direction already applied), milliamperes, volts, degrees C.
struct ServoFeedback {
  double position_deg = 0.0;
  double velocity_deg_s = 0.0;
  double current_ma = 0.0;  ///< 0 when the servo has no current sensor (current_sensed false)
  /// Whether current_ma is a measured current. Models without a current sensor (XL430) report
  /// Present Load instead, at the same address, in load_percent: never read as milliamperes.
  bool current_sensed = true;
  double load_percent = 0.0;  ///< Present Load, % of the maximum torque (signed)
  double voltage_v = 0.0;
  double temperature_c = 0.0;
  /// Hardware Error Status bits (address 70; dxl2::describe_hardware_error names them).
  std::uint8_t hardware_error = 0;
  bool alert = false;  ///< the last status packet had its Alert bit set
  bool moving = false;
  /// True when the latest attempt to read this servo failed: the values above are the last good
  /// ones, kept, never zeroed. Also true before the first successful read.
  bool stale = true;
  bool ever_read = false;
  /// Torque Enable as the bus last set it: set_torque() sets it for all, a REBOOT clears it for
  /// that servo (the firmware comes back with torque off).
  bool torque_enabled = false;
  /// The last reading was outside what the servo can physically report (a corrupted reply, a
  /// wrong model): the values above are not trusted, the servo counts as faulty and arming is
  /// refused until a good reading replaces it.
  bool implausible = false;
  bool led_on = false;      ///< LED as the bus last set it (servo.led)
  double last_ok_s = -1.0;  ///< bus time of the last successful read (seconds)

  std::uint32_t timeouts = 0;    ///< reads that got no reply in time
  std::uint32_t crc_errors = 0;  ///< replies that arrived damaged
  std::uint32_t alerts = 0;      ///< replies with the Alert bit
};

/// One value of a servo's control table in the program's units, for the detail view.
struct ControlValue {
  std::string_view name;  ///< the control table's name ("Temperature Limit"); static storage
  double value = 0.0;
  std::string_view unit;  ///< "C", "V", "deg", "mA", "%", "" (a count, a mode, a flag)
};

/// A servo's control table as read on request (servo.inspect): identity, limits, modes and
/// state. Fixed-size, so it travels in the loop's snapshot without allocating.
struct ServoDetails {
  static constexpr std::size_t kMaxValues = 48;
  int module = -1;          ///< -1: nothing read yet
  double read_at_s = -1.0;  ///< run time of the read
  bool ok = false;          ///< false: the read failed (error says why)
  std::array<char, 96> error{};
  std::array<ControlValue, kMaxValues> values{};
  std::size_t count = 0;
};

/// What one servo's PING said (servo.ping).
struct PingReply {
  std::uint16_t model_number = 0;
  std::uint8_t firmware = 0;
  double round_trip_s = 0.0;  ///< from the request on the wire to the reply, bus clock
};

/// How a bus call went.
enum class BusStatus {
  Ok,
  Partial,  ///< the transaction went out but some servos did not answer (see their feedback)
  Fault,    ///< the bus itself failed: write error, adapter unplugged, not open
};

const char* bus_status_name(BusStatus status);

struct BusResult {
  BusStatus status = BusStatus::Ok;
  std::string message;  ///< empty when Ok

  bool ok() const { return status == BusStatus::Ok; }
  static BusResult success() { return {}; }
};

/// What one bus cycle did (ServoBus::cycle).
struct CycleResult {
  /// The goals' write; nothing when no goals were given (torque off, observing).
  std::optional<BusResult> write;
  BusResult read;  ///< the feedback read that followed, as read_feedback() reports it
};

/// What the start-up scan found, one line per finding, for the operator.
struct ScanReport {
  struct Finding {
    enum class Level { Info, Warning, Error } level = Level::Info;
    std::string message;
    // A constructor, so that add() can emplace in clang 14 too (no emplace of an aggregate).
    Finding() = default;
    Finding(Level l, std::string m) : level(l), message(std::move(m)) {}
  };
  /// One module's servo as the scan found it: a servo may already hold a pose with torque on (a
  /// previous run ended with --end hold), and the start must neither drop it nor claim it limp.
  struct ServoAtStart {
    /// Torque Enable (address 64) as read: 1 on, 0 off, -1 unknown (not found, no reply).
    int torque = -1;
    /// Goal Position (address 116) of a servo found holding, joint degrees: the pose it holds.
    /// Nothing when its torque is off, or the read failed or was outside one turn.
    std::optional<double> goal_deg;
  };
  std::vector<Finding> findings;
  /// Per module, in module order; empty from a bus that does not scan its servos (test doubles),
  /// which then counts as every servo found with torque off.
  std::vector<ServoAtStart> servos;
  std::size_t servos_expected = 0;
  std::size_t servos_found = 0;

  /// Whether module `m`'s servo was found holding (torque on).
  bool holding(std::size_t m) const { return m < servos.size() && servos[m].torque == 1; }

  bool all_found() const { return servos_found == servos_expected; }
  /// Error findings (a missing or duplicated id, a wrong model, an impossible reading) make
  /// holding the present pose unsafe: the loop refuses to arm while any stands.
  bool blocks_arming() const {
    for (const Finding& f : findings) {
      if (f.level == Finding::Level::Error) return true;
    }
    return false;
  }
  void info(std::string m) { add(Finding::Level::Info, std::move(m)); }
  void warning(std::string m) { add(Finding::Level::Warning, std::move(m)); }
  void error(std::string m) { add(Finding::Level::Error, std::move(m)); }
  // Emplaced: push_back of a temporary trips a false -Warray-bounds in g++ 12 when inlined into
  // some callers (a test file with the precompiled catch.hpp).
  void add(Finding::Level level, std::string m) { findings.emplace_back(level, std::move(m)); }
};

/// Counters of the bus as a whole, for the status bar.
struct BusHealth {
  std::uint64_t transactions = 0;
  std::uint64_t replies = 0;
  std::uint64_t timeouts = 0;
  std::uint64_t crc_errors = 0;
  /// Good packets that answered nothing asked (a late reply of an earlier transaction, a
  /// foreign one): discarded, never taken for a reading.
  std::uint64_t stray_replies = 0;
  std::uint64_t faults = 0;          ///< write failures and disconnects
  std::uint64_t bytes_sent = 0;      ///< to the port, every packet
  std::uint64_t bytes_received = 0;  ///< from the port, whatever arrived
  /// Times what a cycle reads changed (ServoBus::feedback_plan() says what it reads now).
  std::uint64_t layout_changes = 0;
  bool connected = false;
  std::uint64_t reconnects = 0;
};

/// The one interface between the console and its servos, in module order (index 0 = head, as
/// in the robot model). Real Dynamixel servos, simulated servos in process (the dry run) and the
/// emulator on a pseudo-terminal all sit behind it. Called from the control thread only.
class ServoBus {
 public:
  virtual ~ServoBus() = default;

  /// Opens the bus and checks every servo the robot profile lists: found, model, settings.
  virtual ScanReport open() = 0;

  /// Puts every servo in the state the console needs (position mode, profile from the robot
  /// model). Torque is cut only where an EEPROM setting must be written, and never on a servo the
  /// scan found holding (its finding says what to do instead): servos keep their torque.
  virtual BusResult configure() = 0;

  /// Torque on or off for every servo.
  virtual BusResult set_torque(bool on) = 0;

  /// Sends one goal per module (joint degrees) in a single transaction.
  virtual BusResult write_goals(std::span<const double> goal_deg) = 0;

  /// Reads every servo's state in as few transactions as the servos allow. `now_s` is the
  /// caller's clock (seconds), stamped on successful readings. A servo that does not answer keeps
  /// its old values, marked stale; the result is then Partial, without a message (the feedback
  /// says which): this runs every control tick and must not allocate.
  virtual BusResult read_feedback(double now_s) = 0;

  /// One control cycle: the goals (an empty span: none, e.g. torque off), then a read of every
  /// servo's feedback stamped `now_s`. A bus that can sends both in one write to the port (one
  /// USB transfer) and waits once; this default calls write_goals() then read_feedback(), and
  /// skips the read after a write that lost the bus. Must not allocate, as read_feedback().
  virtual CycleResult cycle(std::span<const double> goal_deg, double now_s) {
    CycleResult r;
    if (!goal_deg.empty()) {
      r.write = write_goals(goal_deg);
      if (r.write->status == BusStatus::Fault && !health().connected) {
        r.read = {BusStatus::Fault, {}};
        return r;
      }
    }
    r.read = read_feedback(now_s);
    return r;
  }

  /// The state of every module after the last read_feedback().
  virtual std::span<const ServoFeedback> feedback() const = 0;

  /// Reboots one module's servo (clears latched hardware errors; torque comes back off).
  /// Blocking (up to seconds): for tools and tests, never the control tick, which uses
  /// start_reboot() and step_reboot().
  virtual BusResult reboot(std::size_t module) = 0;

  /// Starts rebooting one module's servo without waiting for it. False (with `why`) when another
  /// reboot is under way or the module does not exist.
  virtual bool start_reboot(std::size_t module, double now_s, std::string& why) {
    (void)now_s;
    if (pending_reboot_) {
      why = "another servo is rebooting";
      return false;
    }
    reboot_result_ = reboot(module);
    pending_reboot_ = true;
    return true;
  }
  /// Advances the reboot under way by a bounded step (at most one short transaction) and returns
  /// its result once it is over (settings re-applied, goal = present, torque off); nothing while
  /// it is still under way or when none is. Called once per tick.
  virtual std::optional<BusResult> step_reboot(double now_s) {
    (void)now_s;
    if (!pending_reboot_) return std::nullopt;
    pending_reboot_ = false;
    return reboot_result_;
  }
  /// The module whose reboot is under way, if any.
  virtual std::optional<std::size_t> rebooting() const { return std::nullopt; }

  // ---- One servo at a time, for the operator (servo.ping, servo.led, servo.torque,
  // servo.inspect). Each call is a bounded amount of work the loop can do within a tick: a few
  // short transactions at most; the control-table read advances one block per call. A module
  // that does not exist or a bus that is not open is refused (Fault, with a message), nothing
  // sent. The defaults are for buses without servos of their own (test doubles).

  /// PING of one module's servo (one transaction): model number, firmware, round trip.
  virtual BusResult ping(std::size_t module, PingReply& reply) {
    (void)module;
    (void)reply;
    return {BusStatus::Fault, "this bus cannot ping one servo"};
  }
  /// LED (address 65) of one module's servo on or off (one WRITE); feedback().led_on follows
  /// what the servo acknowledged.
  virtual BusResult set_led(std::size_t module, bool on) {
    (void)module;
    (void)on;
    return {BusStatus::Fault, "this bus has no LEDs"};
  }
  /// Torque Enable (address 64) of one module's servo. On: its position read fresh and Goal
  /// Position = Present Position first (never a lunge to a stale goal). Then the WRITE and a
  /// read-back: feedback().torque_enabled follows what the servo confirmed (unknown after asking
  /// for on counts as off). Partial, with a message, when the servo did not confirm.
  virtual BusResult set_servo_torque(std::size_t module, bool on) {
    (void)module;
    (void)on;
    return {BusStatus::Fault, "this bus cannot switch one servo's torque"};
  }
  /// Starts reading one module's control table for the detail view (servo.inspect); a start
  /// replaces a read under way. False (with `why`) when the module does not exist or the bus is
  /// not open.
  virtual bool start_inspect(std::size_t module, double now_s, std::string& why) {
    (void)module;
    (void)now_s;
    why = "this bus cannot read a servo's control table";
    return false;
  }
  /// Advances the read under way by one READ of one block; once it is over, fills `details`
  /// (module, values in the program's units; ok false and error when it failed) and returns how
  /// it went. Nothing while under way or when none is. Called once per tick.
  virtual std::optional<BusResult> step_inspect(double now_s, ServoDetails& details) {
    (void)now_s;
    (void)details;
    return std::nullopt;
  }

  /// Sets every servo's Bus Watchdog (address 98): the firmware stops a servo whose bus has been
  /// quiet for `timeout_s` (rounded up to its 20 ms units), so that a dead console stops the
  /// robot. 0 turns it off (and clears a watchdog stop). Set while armed, cleared on disarm.
  virtual BusResult set_bus_watchdog(double timeout_s) {
    (void)timeout_s;
    return {BusStatus::Partial, "this bus has no Bus Watchdog"};
  }

  /// Tries to re-open a bus that faulted (adapter unplugged). Cheap to call every tick: it only
  /// retries every so often, and each call does a bounded amount of work (one open attempt or
  /// one short transaction of the re-scan). Returns true once the bus is usable again; the
  /// re-scan's findings are then in last_scan().
  virtual bool try_reconnect(double now_s) = 0;

  /// The findings of the latest open() or completed reconnect.
  virtual const ScanReport& last_scan() const { return no_scan_; }

  virtual void close() = 0;

  virtual BusHealth health() const = 0;

  /// What the operator sees in the status bar: "DRY RUN: 16 simulated servos" or the port.
  virtual std::string describe() const = 0;
  /// What each cycle reads from the servos, for the log at start-up (empty: nothing to say).
  virtual std::string feedback_plan() const { return {}; }
  virtual bool simulated() const = 0;
  /// Where the body is on the ground, for a bus that models it (the dry run's locomotion
  /// model), refreshed by read_feedback(); nullptr for real servos.
  virtual const WorldSample* world() const { return nullptr; }

 private:
  // State of the default (blocking) start_reboot()/step_reboot(); buses that reboot in steps
  // override both.
  bool pending_reboot_ = false;
  BusResult reboot_result_;
  ScanReport no_scan_;
};

}  // namespace snake
