#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/bus/status_parser.hpp"
#include "snake/bus/transport.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// Opens the transport, or says why it cannot (the message goes to the operator).
using TransportOpener = std::function<std::unique_ptr<Transport>(std::string& error)>;

/// Seconds on a monotonic clock, for reply deadlines only. snake-console passes
/// snake::process_seconds (the clock its loop reads); the dry run a virtual one, so that simulated
/// runs are deterministic and need not wait. Readings are never stamped with it: they carry the
/// `now_s` the caller passes (see DynamixelBus).
using BusClock = std::function<double()>;

struct DynamixelBusOptions {
  /// Added to every reply's computed wire time: USB adapter latency and scheduling. Too small
  /// and slow adapters look like silent servos; too large and one silent servo stalls the loop.
  double reply_margin_s = 0.003;
  double reconnect_interval_s = 0.5;
  /// How long a rebooted servo may take to answer a PING again (of the caller's clock).
  double reboot_timeout_s = 2.0;
  /// Set Return Delay Time to 0 on servos that have another value (the operator agreed).
  bool fix_return_delay = false;
  /// Use FAST_SYNC_READ where every servo supports it (X430/X540 firmware 45 and later).
  bool allow_fast_sync_read = true;
  /// Compact feedback: map the items the loop needs into the Indirect Data area at start-up, so
  /// that each cycle reads 8 bytes per servo (position, current, voltage) instead of 21, and 14
  /// (with temperature, hardware error, velocity) every `slow_feedback_period_s` and after an
  /// Alert. Off, or on models without indirect addressing: Present Current..Present
  /// Temperature (126..146) every cycle, as the vendor SDK's examples read.
  bool compact_feedback = true;
  double slow_feedback_period_s = 0.1;
  /// cycle() sends the goals' SYNC_WRITE and the read request in one write to the port (one USB
  /// transfer); off: two writes, as a loop of the vendor SDK's GroupSyncWrite and GroupSyncRead.
  bool one_write_per_cycle = true;
};

/// Dynamixel Protocol 2.0 servos (X-series) over a Transport: the real hardware path, also used
/// against the emulator and, over a loopback, by the dry run.
///
/// Per cycle: one SYNC_WRITE of the goals and one FAST_SYNC_READ of Present Current through
/// Present Temperature (126..146), with SYNC_READ when a servo lacks FAST support or a FAST reply
/// is lost, so that one silent servo never costs the others their feedback. Reply timeouts come
/// from the packet lengths and the baud rate. Readings are stamped with the caller's `now_s` (the
/// latest one it passed, for readings inside set_torque()), never with the BusClock. Called from
/// the control thread only.
class DynamixelBus : public ServoBus {
 public:
  DynamixelBus(const RobotModel& robot, TransportOpener opener, BusClock clock,
               DynamixelBusOptions options = {});

  /// Blocking (the start-up scan): opens the transport, checks every servo of the profile (found,
  /// model, settings, Torque Enable, and the Goal Position of one found holding), looks for
  /// unexpected and duplicated ids and reads every position once. ServoFeedback::torque_enabled
  /// is what each servo reported. Also in last_scan().
  ScanReport open() override;
  /// Position mode, Return Delay Time (when asked), the profiles. A servo that needs an EEPROM
  /// write is switched off first only when the scan found it off (or could not tell); one found
  /// holding keeps its torque and its EEPROM (an Error finding of the scan names it). Nothing
  /// else touches Torque Enable or the Bus Watchdog.
  BusResult configure() override;
  /// On: refused unless every position is freshly read and plausible; then Bus Watchdog off
  /// (clearing a watchdog stop, which would refuse the next write), goal = present, torque on,
  /// and a read-back of Torque Enable: ServoFeedback::torque_enabled follows what each servo
  /// confirmed. Call set_bus_watchdog() after it.
  BusResult set_torque(bool on) override;
  /// Refuses (Fault, nothing sent) a goal that is not finite.
  BusResult write_goals(std::span<const double> goal_deg) override;
  BusResult read_feedback(double now_s) override;
  /// The goals' SYNC_WRITE and the read request in one write to the port (one_write_per_cycle),
  /// the reply awaited once; a non-finite goal is refused (nothing of it sent) and the read
  /// still happens.
  CycleResult cycle(std::span<const double> goal_deg, double now_s) override;
  std::span<const ServoFeedback> feedback() const override { return feedback_; }
  /// Blocking: start_reboot() and step_reboot() run to the end on the bus clock.
  BusResult reboot(std::size_t module) override;
  bool start_reboot(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_reboot(double now_s) override;
  std::optional<std::size_t> rebooting() const override;
  /// SYNC_WRITE of Bus Watchdog (address 98) to every servo: 0 first (clearing a watchdog stop,
  /// which the firmware keeps until 0 is written), then ceil(timeout_s / 20 ms) when timeout_s
  /// is not 0. Refused (Fault, nothing sent) when timeout_s is not finite, negative or beyond
  /// 127 units (2.54 s).
  BusResult set_bus_watchdog(double timeout_s) override;
  BusResult ping(std::size_t module, PingReply& reply) override;
  BusResult set_led(std::size_t module, bool on) override;
  BusResult set_servo_torque(std::size_t module, bool on) override;
  /// Reads Model Number..Operating Mode (0..11), Temperature Limit..Hardware Error Status
  /// (31..70) and Bus Watchdog..Present Temperature (98..146): one READ per step_inspect(), a
  /// lost reply asked again up to twice.
  bool start_inspect(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_inspect(double now_s, ServoDetails& details) override;
  /// A state machine: one open attempt per reconnect_interval_s, then one short transaction per
  /// call (torque off, Bus Watchdog off, then each servo pinged, read and configured, then one
  /// read of every servo). Unexpected and duplicated ids are checked by open() only.
  bool try_reconnect(double now_s) override;
  const ScanReport& last_scan() const override { return last_scan_; }
  void close() override;
  BusHealth health() const override { return health_; }
  std::string describe() const override;
  bool simulated() const override { return false; }

  /// Whether the next cycle uses FAST_SYNC_READ (false while it falls back to SYNC_READ after a
  /// lost FAST reply; for tests and the benchmark).
  bool using_fast_sync_read() const {
    return fast_supported_ && options_.allow_fast_sync_read && fast_backoff_ <= 0;
  }

  /// Seconds one write + read cycle occupies the wire at this baud (the physical limit), for
  /// the layout in use (a fast cycle, for compact feedback).
  double wire_time_per_cycle_s() const;
  /// Whether cycles read the compact Indirect Data layout (false: 126..146).
  bool using_compact_feedback() const { return compact_; }
  /// What each cycle reads and why, for the log: "each cycle: FAST_SYNC_READ of 8 bytes per
  /// servo ...", or the reason compact feedback is off.
  std::string feedback_plan() const override;

 private:
  struct ServoInfo {
    bool found = false;
    std::uint16_t model_number = 0;
    std::uint8_t firmware = 0;
    std::uint8_t return_delay = 0;  ///< 2 us units
    std::uint8_t operating_mode = 0;
    int torque = -1;  ///< Torque Enable as the scan read it: 1, 0, or -1 unknown
    std::optional<std::int32_t> goal_ticks;  ///< Goal Position of a servo found holding
    /// Its Indirect Address 1..14 were read back as the compact layout needs them.
    bool mapped = false;
    std::string unmapped_why;  ///< why not, when the mapping was tried and failed
  };

  /// One servo's scan, configuration or post-REBOOT setup, one transaction per advance(). No
  /// two reads of one job have replies of the same length (dynamixel_detail.hpp, kJobReads):
  /// a late reply of one is never taken for another's.
  enum class Step : std::uint8_t {
    Ping,
    ReadSettings,  ///< ID..Operating Mode (7..11) in one READ: Return Delay Time and the mode
    ReadTorque,
    ReadGoal,
    WriteMode,
    WriteReturnDelay,
    WriteProfileVelocity,
    WriteProfileAcceleration,
    ReadIndirect,    ///< compact feedback: is the layout there already (a previous run)?
    WriteIndirect,   ///< then written in one WRITE
    VerifyIndirect,  ///< and read back: a servo that stores something else is not trusted
    ReadPosition,
    WriteGoal,
    Done,
  };
  struct ServoJob {
    std::size_t module = 0;
    Step step = Step::Done;
    int attempts = 0;
    bool scan = false;       ///< Ping, then read Return Delay Time, Operating Mode, Torque Enable
    bool configure = false;  ///< then position mode, Return Delay Time, profiles
    bool hold = false;       ///< then goal = present (after a REBOOT)
    std::int32_t present_ticks = 0;
    BusResult result;  ///< why it ended early (a missing servo, a refusal, a fault)
  };
  enum class Advance : std::uint8_t { Working, Done, Failed, Fault };

  enum class ReconnectPhase : std::uint8_t {
    Idle,
    TorqueOff,
    WatchdogOff,
    Servos,
    FirstRead,
  };
  enum class RebootPhase : std::uint8_t { None, WaitBack, Setup };

  /// Sends `tx_` and collects replies until `expected` of them were accepted (on_status returns
  /// true) or the deadline passes. A packet on_status rejects (a late reply of an earlier
  /// transaction, a foreign one) is discarded and counted, never taken for an expected reply.
  /// Returns false on a transport fault.
  template <typename OnStatus>
  bool transact(std::size_t expected, double timeout_s, OnStatus&& on_status);
  bool send();
  /// Reads and drops whatever arrives until the line has been quiet for `quiet_s` (at most
  /// `max_s` in all). False on a transport fault.
  bool drain(double quiet_s, double max_s);
  double wire_s(std::size_t bytes) const;
  double reply_timeout_s(std::size_t reply_bytes, std::size_t repliers) const;
  BusResult fault(std::string message);
  bool usable() const { return transport_ != nullptr && link_up_; }
  /// One READ, retried when the reply is lost (not on a refusal).
  BusResult read_one(std::size_t module, dxl2::ControlItem item, std::vector<std::uint8_t>& data);
  BusResult read_one_once(std::size_t module, dxl2::ControlItem item,
                          std::vector<std::uint8_t>& data);
  BusResult write_one_once(std::size_t module, dxl2::ControlItem item, std::uint32_t value);
  BusResult write_bytes_once(std::size_t module, std::uint16_t address,
                             std::span<const std::uint8_t> bytes);
  /// Whether `module`'s servo takes the compact layout (the option, its model's table).
  bool indirect_able(std::size_t module) const;
  BusResult sync_write(dxl2::ControlItem item, const std::vector<std::uint32_t>& values);
  BusResult sync_write_all(dxl2::ControlItem item, std::uint32_t value);
  /// What one cycle's read asks every servo for.
  struct ReadPlan {
    std::uint16_t address = 0;
    std::uint16_t length = 0;
    bool compact = false;
    bool full = true;  ///< compact: the slow items too
  };
  ReadPlan plan_read(double now_s) const;
  /// `keep_tx`: tx_ already holds the goals' SYNC_WRITE, sent in the same write.
  BusResult read_block_fast(const ReadPlan& plan, double now_s, bool keep_tx);
  BusResult read_block_sync(const ReadPlan& plan, double now_s, bool keep_tx);
  /// One read of every servo's block (FAST or SYNC_READ), no fallback: one transaction.
  BusResult read_block_once(double now_s);
  /// read_feedback(), with tx_ already holding the goals when `keep_tx`.
  BusResult read_feedback_after(double now_s, bool keep_tx);
  /// Encodes the goals' SYNC_WRITE into tx_ (cleared first); Fault with nothing encoded for a
  /// goal that is not finite.
  BusResult encode_goals(std::span<const double> goal_deg);
  void apply_block(std::size_t module, std::uint8_t error, std::span<const std::uint8_t> data,
                   const ReadPlan& plan, double now_s);
  /// Compact feedback on when every servo is mapped (after configure, a reconnect, a reboot).
  void update_layout();
  /// Whether the compact layout is wanted for these servos (the option, every model able).
  bool compact_wanted(std::string* why = nullptr) const;
  void mark_missing(std::size_t module);
  /// A READ of Hardware Error Status from each servo whose status had the Alert bit (`only_new`:
  /// only those whose error is not known yet).
  void read_hardware_errors(bool only_new = false);
  /// Reads Torque Enable of every servo back (after the SYNC_WRITE of it; written and read again
  /// while some do not agree) and sets ServoFeedback::torque_enabled from what each reported;
  /// the ids that did not confirm `on` go to `unconfirmed`.
  BusResult confirm_torque(bool on, std::vector<std::uint8_t>& unconfirmed);
  BusResult configure_servo(std::size_t module);
  /// Whether configuring `module` writes an EEPROM setting (Operating Mode, Return Delay Time).
  bool needs_eeprom_write(std::size_t module) const;
  /// The servo has torque on as far as the bus knows (found so by the scan, or switched on
  /// since): EEPROM stays as it is, never written by cutting torque behind the operator's back.
  bool holding(std::size_t module) const { return feedback_[module].torque_enabled; }
  std::size_t module_of(std::uint8_t id) const;

  // Servo jobs (dynamixel_scan.cpp).
  /// A job for `module`; a scan job forgets what was known of the servo first.
  ServoJob make_job(std::size_t module, bool scan, bool configure, bool hold);
  bool applies(const ServoJob& job, Step step) const;
  BusResult ping_once(std::size_t module);
  Step next_step(const ServoJob& job, Step after) const;
  Advance advance(ServoJob& job);
  /// Runs a job to its end (blocking: tools, open(), configure()).
  Advance run_job(ServoJob& job);
  /// The scan findings of one servo after its scan steps (missing, wrong model).
  void report_servo(const ServoJob& job, std::uint64_t crc_before, ScanReport& report) const;
  /// The findings common to open() and a reconnect once every servo is scanned.
  void finish_scan(ScanReport& report);
  /// Error findings for servos whose reading is implausible.
  void report_implausible(ScanReport& report) const;
  void broadcast_ping(std::vector<int>& answers);
  void reset_reconnect();

  const RobotModel& robot_;
  TransportOpener opener_;
  BusClock clock_;
  DynamixelBusOptions options_;
  std::unique_ptr<Transport> transport_;
  bool link_up_ = false;  ///< the transport is open and has not failed (a re-scan may run)
  std::string transport_name_;
  dxl2::StatusParser parser_;
  std::vector<std::uint8_t> ids_;
  std::vector<ServoInfo> info_;
  std::vector<ServoFeedback> feedback_;
  std::vector<std::uint8_t> answered_;  ///< per module, scratch for one read cycle
  std::vector<std::uint8_t> tx_;
  std::vector<std::uint8_t> rx_;
  std::vector<std::uint8_t> data_;
  std::vector<dxl2::FastStatusBlock> blocks_;
  std::vector<std::uint8_t> missing_;
  std::vector<std::int32_t> raw_ticks_;  ///< per module, the last Present Position received
  bool fast_supported_ = false;
  int fast_backoff_ = 0;
  bool compact_ = false;  ///< cycles read the compact Indirect Data layout
  bool full_due_ = true;  ///< the next compact read takes the slow items too (new layout, Alert)
  double last_full_s_ = -1e9;  ///< when the slow items were last read
  std::string layout_why_;     ///< why compact feedback is off, when it was wanted
  bool mapping_lost_ = false;  ///< a compact read found a servo's mapping gone  ///< cycles left on
                               ///< SYNC_READ after a lost FAST reply
  /// The latest time the caller passed (read_feedback, try_reconnect, step_reboot): stamps of
  /// readings taken inside other calls (set_torque) use it, so every stamp is on the caller's
  /// clock and never in its future.
  double last_now_s_ = 0.0;
  double last_reconnect_attempt_s_ = -1e9;
  double wire_busy_until_s_ = 0.0;  ///< when our last packet is through the wire (bus clock)
  BusHealth health_;
  ScanReport last_scan_;

  // servo.inspect (dynamixel_inspect.cpp): the read under way, and the table image it fills.
  /// Why a single-servo call cannot go ahead ("" when it can).
  std::string refusal(std::size_t module) const;
  void fill_details(std::size_t module, double now_s, ServoDetails& details) const;
  bool inspecting_ = false;
  std::size_t inspect_module_ = 0;
  std::size_t inspect_block_ = 0;
  int inspect_attempts_ = 0;
  std::vector<std::uint8_t> inspect_image_;

  ReconnectPhase reconnect_phase_ = ReconnectPhase::Idle;
  ServoJob reconnect_job_;
  ScanReport reconnect_report_;
  std::uint64_t reconnect_crc_before_ = 0;

  RebootPhase reboot_phase_ = RebootPhase::None;
  ServoJob reboot_job_;
  double reboot_deadline_s_ = 0.0;
  BusResult reboot_result_;
};

}  // namespace snake
