#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/control/actions.hpp"
#include "snake/control/event_buffer.hpp"
#include "snake/control/limiter.hpp"
#include "snake/control/loop_config.hpp"
#include "snake/control/motion_source.hpp"
#include "snake/control/setpoints.hpp"
#include "snake/control/supervisor.hpp"
#include "snake/control/tick_record.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// Everything the update of one tick reads: the time, what the bus just read, the operator's
/// commands and the state of slow bus work.
struct TickInput {
  double now_s = 0.0;     ///< the process clock (or a virtual one), seconds
  double period_s = 0.0;  ///< measured since the previous tick
  bool estop = false;     ///< the stop flag was raised since the previous tick
  std::span<const Command> commands;
  BusStatus read = BusStatus::Ok;
  std::span<const ServoFeedback> feedback;
  bool connected = true;
  bool reconnected = false;                 ///< the bus came back during this tick
  const ScanReport* scan = nullptr;         ///< the latest scan's findings (may block arming)
  std::optional<BusResult> reboot_done;     ///< a reboot under way finished this tick...
  std::size_t reboot_module = 0;            ///< ...of this module
  std::optional<std::size_t> rebooting;     ///< the module being rebooted, if any
  bool recording_failed = false;            ///< the recorder could not write (its error() says why)
  std::optional<BusResult> inspect_done;    ///< a servo.inspect read finished this tick...
  const ServoDetails* inspected = nullptr;  ///< ...with these details
};

/// One operator action on one servo (servo.ping, servo.led, servo.torque, servo.inspect).
struct ServoRequest {
  ActionId action = ActionId::ServoPing;
  std::size_t module = 0;
  bool on = false;  ///< servo.led and servo.torque: the state wanted (they toggle)
};

/// What the update asks of the bus, carried out by the loop after it, in this order.
struct BusRequests {
  std::optional<bool> torque;         ///< set_torque(on) for every servo
  std::optional<double> watchdog_s;   ///< set_bus_watchdog(s); 0 turns it off
  std::optional<std::size_t> reboot;  ///< start_reboot(module)
  /// One-servo actions, in the order given (each a few short transactions at most).
  static constexpr std::size_t kMaxServoRequests = 4;
  std::array<ServoRequest, kMaxServoRequests> servo{};
  std::size_t servo_count = 0;
  bool write_goals = false;  ///< write goal_deg() (torque is on)
};

/// The control loop's update, a pure function of its state, the tick's input and the measured
/// period: operator commands, the supervisor's verdicts, the state machine, the setpoints of the
/// motion source (blended, derated) and the limiter. It never touches the bus: it asks
/// (BusRequests) and is told how the asks went (the *_result calls), so every safety behaviour is
/// tested without a bus, and the loop around it stays read -> update -> write.
///
/// Control thread only. update() allocates nothing, locks nothing, does no I/O.
/// Room for "servo id 252 (module 18446744073709551615)": the longest a servo's name can be.
using ServoName = std::array<char, 56>;

class ControlCore {
 public:
  ControlCore(const RobotModel& robot, std::vector<std::unique_ptr<MotionSource>> sources,
              const LoopConfig& config);

  /// Marks the start of the run: event times count from here.
  void start(double now_s);
  /// One tick's update. The returned requests stay valid until the next update.
  const BusRequests& update(const TickInput& in);

  /// How the requests went (the loop calls these right after carrying each out). A failed
  /// torque on is followed by torque off for every servo that had none before the request (the
  /// loop's rule: none keeps it, and a servo that was holding is never dropped by it).
  void torque_result(bool on, const BusResult& result, double now_s);
  void watchdog_result(double timeout_s, const BusResult& result, double now_s);
  void reboot_started(std::size_t module, bool ok, std::string_view why, double now_s);
  void write_result(const BusResult& result, double now_s);
  // servo_actions.cpp: how the one-servo requests went.
  void ping_result(std::size_t module, const BusResult& result, const PingReply& reply,
                   double now_s);
  void led_result(std::size_t module, bool on, const BusResult& result, double now_s);
  /// `torque_now`: the servo's Torque Enable as the bus confirmed it afterwards.
  void servo_torque_result(std::size_t module, bool on, const BusResult& result, bool torque_now,
                           double now_s);
  void inspect_started(std::size_t module, bool ok, std::string_view why, double now_s);

  /// After the start-up scan: the servos found holding with torque on (`holding`, per module; a
  /// previous run ended with --end hold) keep it. When every servo holds and nothing blocks
  /// arming (the scan's Error findings, the checks of motion.arm on `feedback`), the state becomes
  /// Armed holding `goal_deg` (the servos' own goals, joint degrees) exactly, and the next update
  /// sets the Bus Watchdog as arming does; nothing moves until the operator starts a gait.
  /// Otherwise it stays Disarmed with torque_expected() as found, and a warning names them.
  /// Call after start(), before the first update. Returns whether it armed. (holding_start.cpp)
  bool adopt_holding(std::span<const std::uint8_t> holding, std::span<const double> goal_deg,
                     std::span<const ServoFeedback> feedback, const ScanReport& scan, double now_s);
  /// Latches EStop now (the loop's quit path).
  void latch_estop(double now_s, const char* why);
  /// A line from outside the tick (start-up findings), into this tick's events.
  void note(EventKind kind, std::string_view text, double now_s);

  /// The events emitted since the loop last drained them.
  EventBuffer& events() { return events_; }
  const EventBuffer& events() const { return events_; }

  // State, for the snapshot and the recording.
  MotionState state() const { return state_; }
  std::string_view reason() const { return reason_.data(); }
  const std::array<char, ControlEvent::kTextCapacity>& reason_text() const { return reason_; }
  /// Why arming is refused right now ("" when it is not).
  std::string_view arm_block() const { return arm_block_.data(); }
  const std::array<char, ControlEvent::kTextCapacity>& arm_block_text() const { return arm_block_; }
  bool torque_on() const;
  bool quit_requested() const { return quit_requested_; }
  std::size_t selected() const { return selected_; }
  const MotionSource& source() const { return *sources_[selected_]; }
  std::size_t source_count() const { return sources_.size(); }
  const MotionSource& source(std::size_t i) const { return *sources_[i]; }
  std::size_t source_index(std::string_view name) const;  ///< source_count() when unknown
  /// Puts `next` in place of source `index` and returns the one it replaced. The caller makes
  /// sure that source is not moving (ControlLoop's teach-in slot). It starts from its beginning.
  std::unique_ptr<MotionSource> replace_source(std::size_t index,
                                               std::unique_ptr<MotionSource> next);
  double speed() const { return speed_; }
  int direction() const { return direction_; }
  Orientation orientation() const { return orientation_; }
  bool blending() const { return setpoints_.blending(); }
  std::span<const double> desired_deg() const { return setpoints_.target(); }
  std::span<const double> goal_deg() const { return limiter_.goal_deg(); }
  const Limiter& limiter() const { return limiter_; }
  const Supervisor& supervisor() const { return supervisor_; }
  bool lease_required() const { return lease_required_ && state_ == MotionState::Running; }
  double lease_left_s(double now_s) const;
  /// Per module: whether the servo has torque as far as the console has commanded it (a reboot
  /// turns one off).
  std::span<const std::uint8_t> torque_expected() const { return torque_expected_; }
  bool recording_failed() const { return recording_failed_; }
  /// The module whose hardware error latched the Fault, -1 for none (cleared with the fault).
  int fault_module() const { return fault_module_; }
  /// The newest servo.inspect read (module -1 before the first); read_at_s in run time.
  const ServoDetails& details() const { return details_; }

 private:
  // operator_commands.cpp: one operator command.
  void handle(const Command& command, const TickInput& in);
  void handle_edit(const Command& command);
  void handle_steer(const Command& command);
  void handle_reboot(const Command& command);
  void handle_release(const Command& command, const TickInput& in);
  // sequence_commands.cpp: the sequence gates, abort, and jogging one joint (teach-in).
  void handle_gate(const Command& command);
  void handle_abort(const Command& command);
  void handle_jog(const Command& command);
  /// Logs a running sequence's new phase and its gates; a one-shot sequence that has played its
  /// last phase ramps to rest.
  void watch_sequence();
  // servo_actions.cpp: the one-servo actions.
  /// The module of a servo command's id, or nothing (with a warning: no id, unknown id).
  std::optional<std::size_t> servo_module(const Command& command);
  void handle_servo(const Command& command, const TickInput& in);
  void handle_servo_torque(std::size_t module, const TickInput& in);
  bool ask_servo(ActionId action, std::size_t module, bool on);
  void on_inspect_done(const TickInput& in);
  /// "servo id 7 (module 6)" into `out`.
  const char* who(std::size_t module, ServoName& out) const;
  void renew_lease(double now_s, double lease_s);
  void select_source(std::size_t index);

  // control_core.cpp: the state machine.
  void arm(const TickInput& in);
  void disarm();
  void clear_fault(const TickInput& in);
  void begin_stop(const char* why);
  void latch(MotionState state, const char* why);
  void hold_present(std::span<const ServoFeedback> feedback);
  void hold_goal();
  void supervise(const TickInput& in);
  // holding_start.cpp: servos that hold while disarmed.
  void warn_silent_holders(const TickInput& in);
  void on_bus_fault();
  void on_reconnected();
  void on_reboot_done(const TickInput& in);
  void update_arm_block(const TickInput& in);
  void compute_goals(const TickInput& in);
  MotionSource& selected_source() { return *sources_[selected_]; }
  double transition_s() const;
  bool latched() const { return state_ == MotionState::Fault || state_ == MotionState::EStop; }
  bool moving() const { return state_ == MotionState::Running || state_ == MotionState::Stopping; }

  const RobotModel& robot_;
  const LoopConfig& config_;
  std::vector<std::unique_ptr<MotionSource>> sources_;
  Setpoints setpoints_;
  Limiter limiter_;
  Supervisor supervisor_;
  EventBuffer events_;
  BusRequests requests_;

  MotionState state_ = MotionState::Disarmed;
  std::array<char, ControlEvent::kTextCapacity> reason_{};
  std::array<char, ControlEvent::kTextCapacity> arm_block_{};
  std::size_t selected_ = 0;
  double start_s_ = 0.0;
  std::uint64_t tick_ = 0;
  double speed_ = 1.0;
  int direction_ = 1;
  Orientation orientation_ = Orientation::Upright;
  double motion_scale_ = 0.0;  ///< 1 while running, ramping to 0 while stopping
  bool lease_required_ = false;
  /// The next motion.start begins the selected source from its start (after sequence.abort, or a
  /// sequence that finished) instead of resuming it.
  bool restart_on_start_ = false;
  std::vector<double> jog_pose_;
  /// What watch_sequence() saw last tick: phase index and whether it waited (phase -1: none).
  int seen_phase_ = -1;
  bool seen_waiting_ = false;    ///< scratch for servo.jog_*: the held pose with one joint moved
  double lease_until_s_ = -1e9;  ///< held motion stops after this (the input lease)
  double last_write_ok_s_ = 0.0;
  bool limp_ = false;             ///< torque cut while latched (limp stop policy, disarm, bus loss)
  bool latched_unarmed_ = false;  ///< the latch came while disarmed: clearing it never arms
  bool quit_requested_ = false;
  bool bus_fault_reported_ = false;
  bool recording_failed_ = false;
  bool watchdog_warned_ = false;
  bool watchdog_pending_ = false;  ///< armed by adopt_holding(): set the Bus Watchdog next update
  int fault_module_ = -1;
  ServoDetails details_;
  /// Hardware errors that make the firmware cut a servo's torque (Shutdown, address 63; the
  /// model's factory value, which the console never changes).
  std::uint8_t shutdown_bits_ = 0x34;
  std::vector<std::uint8_t> torque_expected_;
  std::vector<std::uint8_t> silent_warned_;  ///< per module: warned as a silent holder
  std::vector<double> present_;              ///< scratch: present positions as a pose
};

}  // namespace snake
