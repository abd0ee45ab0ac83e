// The control loop's update: the state machine, supervision and goals of one tick (no bus).
#include "snake/control/control_core.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "snake/model/servo_model.hpp"

namespace snake {
namespace {

template <std::size_t N, typename... Args>
void format_to(std::array<char, N>& to, const char* format, Args... args) {
  std::snprintf(to.data(), N, format, args...);
}

}  // namespace

ControlCore::ControlCore(const RobotModel& robot,
                         std::vector<std::unique_ptr<MotionSource>> sources,
                         const LoopConfig& config)
    : robot_(robot),
      config_(config),
      sources_(std::move(sources)),
      setpoints_(robot.module_count()),
      limiter_(robot),
      supervisor_(robot, config),
      torque_expected_(robot.module_count(), 0),
      silent_warned_(robot.module_count(), 0),
      present_(robot.module_count(), 0.0) {
  jog_pose_.resize(robot.module_count());
  if (const ServoModelInfo* model = servo_model_named(robot.servo_model)) {
    shutdown_bits_ = model->factory.shutdown;
  }
  const std::size_t sidewinding = source_index("sidewinding");
  selected_ = sidewinding < sources_.size() ? sidewinding : 0;
}

std::size_t ControlCore::source_index(std::string_view name) const {
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    if (sources_[i]->name() == name) return i;
  }
  return sources_.size();
}

void ControlCore::start(double now_s) {
  start_s_ = now_s;
  events_.stamp(0.0, tick_);
}

void ControlCore::note(EventKind kind, std::string_view text, double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  events_.add(kind, "%.*s", static_cast<int>(text.size()), text.data());
}

double ControlCore::transition_s() const {
  const double t = sources_.empty() ? 0.0 : sources_[selected_]->transition_s();
  return t > 0.0 ? t : config_.default_transition_s;
}

bool ControlCore::torque_on() const {
  switch (state_) {
    case MotionState::Armed:
    case MotionState::Running:
    case MotionState::Stopping:
      return true;
    case MotionState::Fault:
    case MotionState::EStop:
      return !limp_;
    case MotionState::Disarmed:
      return false;
  }
  return false;
}

double ControlCore::lease_left_s(double now_s) const {
  return std::max(0.0, lease_until_s_ - now_s);
}

void ControlCore::renew_lease(double now_s, double lease_s) {
  // A repeat never shortens the lease already granted (the first one covers the auto-repeat
  // delay; a repeat that comes early must not cut it).
  lease_until_s_ = std::max(lease_until_s_, now_s + lease_s);
}

void ControlCore::hold_present(std::span<const ServoFeedback> feedback) {
  for (std::size_t n = 0; n < present_.size() && n < feedback.size(); ++n) {
    present_[n] = feedback[n].position_deg;
  }
  limiter_.reset(present_);  // clamps to the joint limits
  setpoints_.hold(limiter_.goal_deg());
  motion_scale_ = 0.0;
}

void ControlCore::hold_goal() {
  // Freeze the commanded pose where it is this instant, at rest: the goal stops changing at
  // once (the servos' own profiles decelerate the last few degrees).
  const std::span<const double> goal = limiter_.goal_deg();
  std::copy(goal.begin(), goal.end(), present_.begin());
  limiter_.reset(present_);
  setpoints_.hold(present_);
  motion_scale_ = 0.0;
}

void ControlCore::latch(MotionState state, const char* why) {
  const bool had_torque = torque_on();
  state_ = state;
  fault_module_ = -1;  // a hardware error's latch names its module right after (supervise())
  format_to(reason_, "%s", why);
  hold_goal();
  if (robot_.stop_policy == StopPolicy::Limp && had_torque) {
    requests_.torque = false;
    requests_.watchdog_s = 0.0;
    limp_ = true;
  }
  // Latched while disarmed: nothing was armed, so nothing holds for the console (servos held one
  // by one keep their own torque) and the clear returns to Disarmed: it must never arm.
  latched_unarmed_ = !had_torque;
  if (!had_torque) limp_ = true;
  // EStop is only ever the operator's stop (the stop key, the stop flag of a signal or the UI,
  // a quit): an action, not a fault; Fault is what went wrong.
  const bool stop = state == MotionState::EStop;
  events_.add(stop ? EventKind::Action : EventKind::Fault,
              "%s: %s (%s; motion.clear_fault to recover)", stop ? "STOP" : "FAULT", why,
              limp_ ? "torque off" : (had_torque ? "holding" : "nothing was moving"));
}

void ControlCore::latch_estop(double now_s, const char* why) {
  events_.stamp(now_s - start_s_, tick_);
  if (!latched()) latch(MotionState::EStop, why);
}

void ControlCore::begin_stop(const char* why) {
  if (state_ != MotionState::Running) return;
  state_ = MotionState::Stopping;
  format_to(reason_, "%s", why);
  events_.add(EventKind::Action, "stopping: %s", why);
}

void ControlCore::update_arm_block(const TickInput& in) {
  arm_block_[0] = '\0';
  if (!in.connected) {
    format_to(arm_block_, "the bus is not connected");
    return;
  }
  if (in.scan != nullptr) {
    for (const ScanReport::Finding& f : in.scan->findings) {
      if (f.level != ScanReport::Finding::Level::Error) continue;
      format_to(arm_block_, "%s", f.message.c_str());
      return;
    }
  }
  for (std::size_t n = 0; n < in.feedback.size() && n < robot_.module_count(); ++n) {
    const ServoFeedback& f = in.feedback[n];
    const int id = robot_.modules[n].servo_id;
    if (in.rebooting && *in.rebooting == n) continue;  // said below: it is rebooting
    if (f.alert || f.hardware_error != 0) {
      // Its firmware keeps torque off until a reboot: arming would claim a servo that is limp.
      describe_servo_error(arm_block_, id, n, f, supervisor_.firmware_temperature_limit_c(),
                           "still has");
      return;
    }
    if (f.implausible) {
      format_to(arm_block_, "servo id %d reports an impossible position: not holding it", id);
      return;
    }
    // One lost reply is not a reason to refuse; a servo silent past the watchdog is.
    if (!f.ever_read || (f.stale && in.now_s - f.last_ok_s > config_.stale_timeout_s)) {
      format_to(arm_block_, "servo id %d is not answering: its present pose is unknown", id);
      return;
    }
  }
  if (in.rebooting) {
    format_to(arm_block_, "servo id %d is rebooting", robot_.modules[*in.rebooting].servo_id);
  }
}

void ControlCore::arm(const TickInput& in) {
  const bool some_limp =
      std::find(torque_expected_.begin(), torque_expected_.end(), 0) != torque_expected_.end();
  if (state_ == MotionState::Armed && some_limp && !setpoints_.blending()) {
    // Armed with a servo switched off (servo.torque): arming puts torque back on every one,
    // each holding where it is now.
    hold_present(in.feedback);
    requests_.torque = true;
    events_.add(EventKind::Action, "armed: torque back on every servo, holding the present pose");
    return;
  }
  if (state_ != MotionState::Disarmed) {
    events_.add(EventKind::Warning, "motion.arm ignored: %s",
                latched() ? "clear the fault first (motion.clear_fault)" : "already armed");
    return;
  }
  if (arm_block_[0] != '\0') {
    events_.add(EventKind::Warning, "cannot arm: %s", arm_block_.data());
    return;
  }
  // Arming holds the present pose: goals are seeded from the positions just read.
  hold_present(in.feedback);
  supervisor_.forget_hardware_errors();
  limp_ = false;
  last_write_ok_s_ = in.now_s;
  state_ = MotionState::Armed;
  requests_.torque = true;
  if (config_.bus_watchdog_s > 0.0) requests_.watchdog_s = config_.bus_watchdog_s;
  events_.add(EventKind::Action, "armed: holding the present pose");
}

void ControlCore::disarm() {
  requests_.torque = false;
  requests_.watchdog_s = 0.0;
  motion_scale_ = 0.0;
  if (latched()) {
    limp_ = true;  // still latched, now without torque
  } else {
    state_ = MotionState::Disarmed;
  }
  events_.add(EventKind::Action, "disarmed: torque off");
}

void ControlCore::clear_fault(const TickInput& in) {
  if (!latched()) return;
  if (torque_on() && in.connected && arm_block_[0] != '\0') {
    // Clearing a latch that holds re-arms every servo; that cannot work yet (a servo still in
    // hardware error would re-latch the fault at once), and disarming instead would drop a
    // robot that holds. Stay latched, holding, and say what is still wrong.
    events_.add(EventKind::Warning, "motion.clear_fault refused, still %s (holding): %s",
                state_ == MotionState::EStop ? "STOP" : "FAULT", arm_block_.data());
    return;
  }
  reason_[0] = '\0';
  fault_module_ = -1;
  supervisor_.forget_hardware_errors();
  if (limp_ || !in.connected || arm_block_[0] != '\0') {
    // Torque is off (or the servos cannot be trusted): observe until the operator arms.
    state_ = MotionState::Disarmed;
    limp_ = false;
    if (!latched_unarmed_) {
      requests_.torque = false;  // whatever still had torque lets go, as "disarmed" says
      requests_.watchdog_s = 0.0;
    }
    latched_unarmed_ = false;
    events_.add(EventKind::Action, "fault cleared: disarmed%s%s",
                arm_block_[0] != '\0' ? "; cannot arm yet: " : "", arm_block_.data());
    return;
  }
  // Re-arm: every servo gets torque (a rebooted one came back without), holding where the
  // servos are now, whatever happened meanwhile.
  state_ = MotionState::Disarmed;
  arm(in);
  if (state_ == MotionState::Armed) {
    events_.add(EventKind::Action, "fault cleared: armed, every servo holding its present pose");
  }
}

void ControlCore::on_bus_fault() {
  if (!bus_fault_reported_) {
    if (state_ != MotionState::Disarmed && !latched()) {
      latch(MotionState::Fault, "bus fault: serial adapter unplugged or failing");
    } else {
      events_.add(EventKind::Warning, "bus fault: the bus is not answering");
    }
  }
  bus_fault_reported_ = true;
}

void ControlCore::on_reconnected() {
  bus_fault_reported_ = false;
  // Back, but the servos may have lost power: torque is off as far as anyone knows. A latched
  // stop stays latched until the operator clears it; otherwise observe until armed again.
  std::fill(torque_expected_.begin(), torque_expected_.end(), 0);
  if (latched()) {
    limp_ = true;
    events_.add(EventKind::Info,
                "bus reconnected: still %s (%s); motion.clear_fault, then motion.arm",
                state_ == MotionState::EStop ? "STOP" : "FAULT", reason_.data());
  } else {
    state_ = MotionState::Disarmed;
    events_.add(EventKind::Info, "bus reconnected: disarmed, re-seeding from the servos");
  }
  motion_scale_ = 0.0;
}

void ControlCore::on_reboot_done(const TickInput& in) {
  const std::size_t m = std::min(in.reboot_module, robot_.module_count() - 1);
  const int id = robot_.modules[m].servo_id;
  const BusResult& r = *in.reboot_done;
  supervisor_.forget_hardware_error(m);
  torque_expected_[m] = 0;
  if (!r.ok()) {
    events_.add(EventKind::Warning, "servo %d reboot: %s", id, r.message.c_str());
    return;
  }
  events_.add(EventKind::Action, "servo %d rebooted: settings re-applied, goal = present", id);
  if (state_ == MotionState::Armed) {
    // Holding: the others never let go; the rebooted one takes torque again at its present
    // pose, so that the state's "armed" is true of every servo.
    hold_present(in.feedback);
    requests_.torque = true;
    events_.add(EventKind::Info, "servo %d back: torque on, holding the present pose", id);
  } else if (latched()) {
    events_.add(EventKind::Info,
                "servo %d has no torque: motion.clear_fault re-arms every servo at its present "
                "pose",
                id);
  }
}

void ControlCore::supervise(const TickInput& in) {
  const SupervisorVerdict v = supervisor_.check(
      {in.now_s, in.period_s, in.feedback, torque_on(), latched(), state_ == MotionState::Running},
      events_);
  if (v.fault) {
    latch(MotionState::Fault, v.why.data());
    fault_module_ = v.hardware_module;
  }
  if (v.stop) begin_stop(v.why.data());
  // A hardware error listed in Shutdown has cut that servo's torque in its firmware: say so,
  // so that every servo has torque as the console says.
  for (std::size_t n = 0; n < in.feedback.size() && n < torque_expected_.size(); ++n) {
    if ((in.feedback[n].hardware_error & shutdown_bits_) != 0) torque_expected_[n] = 0;
  }

  if (state_ == MotionState::Disarmed) warn_silent_holders(in);

  // The operator-input lease: motion started by a held key lasts only while it is held.
  if (state_ == MotionState::Running && lease_required_ && in.now_s > lease_until_s_) {
    begin_stop("input lease expired (no operator input)");
  }
}

void ControlCore::compute_goals(const TickInput& in) {
  if (state_ == MotionState::Stopping) {
    motion_scale_ = std::max(0.0, motion_scale_ - in.period_s / config_.stop_ramp_s);
  }
  MotionStep step;
  step.wall_dt_s = in.period_s;
  step.source_dt_s = in.period_s * motion_scale_ * speed_ * direction_;
  step.orientation = orientation_;
  step.amplitude_factor = supervisor_.derate();
  step.joint_speed_limit_deg_s = robot_.max_joint_speed_deg_s;
  step.clock_speed = speed_;
  step.min_edit_share = config_.min_edit_share;
  MotionSource* src = sources_.empty() ? nullptr : sources_[selected_].get();
  const std::span<const double> target = setpoints_.compute(src, moving(), motion_scale_, step);
  if (setpoints_.reached_home()) events_.add(EventKind::Info, "home: holding the straight pose");
  if (!torque_on()) {
    // Observing (or limp): the goal follows the servos, so arming never jumps.
    for (std::size_t n = 0; n < present_.size() && n < in.feedback.size(); ++n) {
      if (!in.feedback[n].implausible) present_[n] = in.feedback[n].position_deg;
    }
    limiter_.reset(present_);
    return;
  }
  if (latched()) return;               // holding the latched pose exactly
  limiter_.step(target, in.period_s);  // holds any non-finite target's goal where it was
  if (limiter_.nonfinite_count() != 0) {
    latch(MotionState::Fault, "the motion source produced a non-finite angle");
    return;
  }
  // A stop whose ramp has brought the source to rest, and whose goals have caught up and stand
  // still, becomes an exact hold: from here the goal does not change at all.
  if (state_ == MotionState::Stopping && motion_scale_ <= 0.0 && limiter_.at_rest(target)) {
    state_ = MotionState::Armed;
    hold_goal();
    events_.add(EventKind::Info, "at rest: holding");
  }
}

const BusRequests& ControlCore::update(const TickInput& in) {
  requests_ = BusRequests{};
  events_.stamp(in.now_s - start_s_, tick_);
  if (watchdog_pending_) {
    // Armed by adopt_holding(): the Bus Watchdog as arming sets it (0 first, which also clears
    // a watchdog stop that would refuse every goal). A disarm in this tick overrides it.
    watchdog_pending_ = false;
    if (torque_on()) requests_.watchdog_s = config_.bus_watchdog_s;
  }
  // Why arming would be refused matters while disarmed or latched (shown, and checked by
  // motion.arm and motion.clear_fault); a moving robot has nothing to arm.
  if (state_ == MotionState::Disarmed || latched()) {
    update_arm_block(in);
  } else {
    arm_block_[0] = '\0';
  }

  // The stop comes before anything else.
  if (in.estop && state_ != MotionState::EStop) latch(MotionState::EStop, "stop requested");
  for (const Command& c : in.commands) handle(c, in);

  if (in.read == BusStatus::Fault || !in.connected) {
    on_bus_fault();
  } else {
    bus_fault_reported_ = false;
    supervise(in);
  }
  if (in.reconnected) on_reconnected();

  if (in.reboot_done) on_reboot_done(in);
  if (in.inspect_done) on_inspect_done(in);
  if (in.recording_failed && !recording_failed_) {
    recording_failed_ = true;
    // The record of what the robot does is part of the product: without it, the gait stops
    // (a controlled stop; the robot keeps holding) and the run's exit status says so.
    events_.add(EventKind::Fault,
                "the recording cannot be written (disk full?): stopping the gait, holding; the "
                "run's exit status says so");
    begin_stop("the recording failed");
  }

  compute_goals(in);
  watch_sequence();
  requests_.write_goals = torque_on() && in.connected;
  ++tick_;
  return requests_;
}

void ControlCore::torque_result(bool on, const BusResult& result, double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  if (result.ok()) {
    std::fill(torque_expected_.begin(), torque_expected_.end(), on ? 1 : 0);
    return;
  }
  if (on) {
    // The loop has taken torque off again every servo that had none before the request (some
    // may have taken it); those that held before keep holding, as torque_expected_ says.
    const bool some_hold =
        std::find(torque_expected_.begin(), torque_expected_.end(), 1) != torque_expected_.end();
    if (latched() && !some_hold) limp_ = true;
  }
  if (on && (state_ == MotionState::Armed || moving())) {
    // Armed (and perhaps started) in this tick: without torque nothing may claim to hold.
    state_ = MotionState::Disarmed;
    motion_scale_ = 0.0;
    events_.add(EventKind::Warning, "cannot arm: %s", result.message.c_str());
  } else if (on && latched()) {
    events_.add(EventKind::Warning, "torque on failed, now %s: %s",
                limp_ ? "without torque" : "the servos that held keep holding",
                result.message.c_str());
  } else {
    events_.add(EventKind::Warning, "torque %s failed: %s", on ? "on" : "off",
                result.message.c_str());
  }
}

void ControlCore::watchdog_result(double timeout_s, const BusResult& result, double now_s) {
  if (result.ok() || watchdog_warned_) return;
  watchdog_warned_ = true;
  events_.stamp(now_s - start_s_, tick_);
  events_.add(EventKind::Warning,
              "Bus Watchdog %s: %s (a console that dies will not stop these servos by itself)",
              timeout_s > 0.0 ? "not set" : "not cleared", result.message.c_str());
}

void ControlCore::reboot_started(std::size_t module, bool ok, std::string_view why, double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  const int id = robot_.modules[module].servo_id;
  if (!ok) {
    events_.add(EventKind::Warning, "servo.reboot %d refused: %.*s", id,
                static_cast<int>(why.size()), why.data());
    return;
  }
  torque_expected_[module] = 0;
  events_.add(EventKind::Action, "servo %d rebooting", id);
}

void ControlCore::write_result(const BusResult& result, double now_s) {
  events_.stamp(now_s - start_s_, tick_);
  if (result.ok()) {
    last_write_ok_s_ = now_s;
  } else if (!latched()) {
    latch(MotionState::Fault,
          result.message.empty() ? "goal write failed" : result.message.c_str());
  }
  if (now_s - last_write_ok_s_ > config_.write_timeout_s && !latched() && torque_on()) {
    char why[ControlEvent::kTextCapacity];
    std::snprintf(why, sizeof why, "no successful goal write for %.0f ms (limit %.0f ms)",
                  (now_s - last_write_ok_s_) * 1e3, config_.write_timeout_s * 1e3);
    latch(MotionState::Fault, why);
  }
}

}  // namespace snake
