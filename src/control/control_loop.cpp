#include "snake/control/control_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <thread>

#include "snake/control/recorder.hpp"

namespace snake {
namespace {

constexpr double kWarnBelowLimitC = 10.0;  ///< warn at the temperature limit minus this
constexpr double kStopBelowLimitC = 5.0;   ///< stop the gait at the limit minus this
constexpr double kCurrentWarnShare = 0.8;  ///< warn at this share of the current limit
constexpr double kMinDerate = 0.5;         ///< amplitude factor just before a thermal stop
constexpr double kDerateSlewPerS = 0.5;    ///< how fast derating changes (no jumps)

double smoothstep(double a) {
  a = std::clamp(a, 0.0, 1.0);
  return a * a * (3.0 - 2.0 * a);
}

/// 1 below `start`, falling linearly to kMinDerate at `end`.
double derate_between(double value, double start, double end) {
  if (value <= start) return 1.0;
  if (value >= end) return kMinDerate;
  return 1.0 - (1.0 - kMinDerate) * (value - start) / (end - start);
}

LoopSnapshot sized_snapshot(std::size_t modules, std::size_t max_params) {
  LoopSnapshot s;
  s.param_value.assign(max_params, 0.0);
  s.param_target.assign(max_params, 0.0);
  s.desired_deg.assign(modules, 0.0);
  s.goal_deg.assign(modules, 0.0);
  s.feedback.assign(modules, ServoFeedback{});
  s.clamp_bits.assign(modules, 0);
  return s;
}

std::size_t max_param_count(std::vector<GaitSpec>& gaits) {
  std::size_t n = 0;
  for (GaitSpec& g : gaits) n = std::max(n, gait_params(g).size());
  return n;
}

template <std::size_t N>
void copy_text(std::array<char, N>& to, const char* from) {
  std::snprintf(to.data(), N, "%s", from);
}

}  // namespace

ControlLoop::ControlLoop(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                         LoopConfig config)
    : robot_(robot),
      file_gaits_(std::move(gaits)),
      bus_(bus),
      config_(config),
      sampler_(robot),
      limiter_(robot),
      snapshot_(sized_snapshot(robot.module_count(), max_param_count(file_gaits_))),
      snapshots_(snapshot_) {
  // Every gait gets its working copy and parameter table now, so that selecting one in a tick
  // allocates nothing. The vector never grows again: ParamRef pointers stay valid.
  runtime_.reserve(file_gaits_.size());
  for (const GaitSpec& g : file_gaits_) {
    runtime_.push_back(GaitRuntime{g, {}, {}, {}});
    GaitRuntime& rt = runtime_.back();
    rt.params = gait_params(rt.working);
    for (const ParamRef& p : rt.params) {
      rt.paths.push_back(p.path);
      rt.targets.push_back(*p.value);
    }
  }
  const std::size_t n = robot.module_count();
  frame_ = GaitFrame(n);
  target_.assign(n, 0.0);
  blend_from_.assign(n, 0.0);
  hold_pose_.assign(n, 0.0);
  current_filtered_.assign(n, 0.0);
  hardware_reported_.assign(n, 0);
  record_.resize(n, max_param_count(file_gaits_));
  const std::size_t sidewinding = gait_index("sidewinding");
  gait_ = sidewinding < runtime_.size() ? sidewinding : 0;
}

ControlLoop::~ControlLoop() = default;

std::size_t ControlLoop::gait_index(std::string_view name) const {
  for (std::size_t i = 0; i < file_gaits_.size(); ++i) {
    if (file_gaits_[i].name == name) return i;
  }
  return file_gaits_.size();
}

std::string_view ControlLoop::reason() const {
  return std::string_view(reason_.data());
}

bool ControlLoop::submit(const Command& command) {
  return commands_.push(command);
}

void ControlLoop::set_script(std::vector<TimedCommand> steps) {
  script_ = std::move(steps);
  next_step_ = 0;
}

double ControlLoop::transition_s() const {
  const double t = file_gaits_.empty() ? 0.0 : file_gaits_[gait_].transition_s;
  return t > 0.0 ? t : config_.default_transition_s;
}

void ControlLoop::event(EventKind kind, double now_s, const char* format, ...) {
  ControlEvent e;
  e.t_s = now_s - start_s_;
  e.tick = tick_;
  e.kind = kind;
  va_list args;
  va_start(args, format);
  std::vsnprintf(e.text.data(), e.text.size(), format, args);
  va_end(args);
  // The snapshot keeps the newest kEvents, oldest first.
  auto& ring = snapshot_.events;
  std::rotate(ring.begin(), ring.begin() + 1, ring.end());
  ring.back() = e;
  ++snapshot_.event_count;
  if (recorder_ != nullptr) recorder_->record_event(e);
}

void ControlLoop::note(EventKind kind, std::string_view text, double now_s) {
  event(kind, now_s, "%.*s", static_cast<int>(text.size()), text.data());
}

ScanReport ControlLoop::start(double now_s) {
  start_s_ = now_s;
  started_ = true;
  last_tick_s_ = now_s;
  ScanReport report = bus_.open();
  for (const ScanReport::Finding& f : report.findings) {
    const EventKind kind = f.level == ScanReport::Finding::Level::Info      ? EventKind::Info
                           : f.level == ScanReport::Finding::Level::Warning ? EventKind::Warning
                                                                            : EventKind::Fault;
    event(kind, now_s, "%s", f.message.c_str());
  }
  if (bus_.health().connected) {
    const BusResult configured = bus_.configure();
    if (!configured.ok()) event(EventKind::Warning, now_s, "%s", configured.message.c_str());
    bus_.read_feedback(now_s);
  }
  event(EventKind::Info, now_s, "%s: observing only until armed", bus_.describe().c_str());
  return report;
}

bool ControlLoop::torque_on_state() const {
  switch (state_) {
    case MotionState::Armed:
    case MotionState::Running:
    case MotionState::Stopping:
      return true;
    case MotionState::Fault:
    case MotionState::EStop:
      return !limp_ && bus_.health().connected;
    case MotionState::Disarmed:
      return false;
  }
  return false;
}

void ControlLoop::hold_here() {
  // Freeze the commanded pose where it is this instant: the goal stops moving at once (the
  // servos' own profiles decelerate the last few degrees).
  const std::span<const double> goal = limiter_.goal_deg();
  std::copy(goal.begin(), goal.end(), hold_pose_.begin());
  limiter_.reset(hold_pose_);
  motion_scale_ = 0.0;
  homing_ = false;
  blend_duration_s_ = 0.0;
}

void ControlLoop::latch(MotionState state, double now_s, const char* why) {
  const bool was_moving = state_ != MotionState::Disarmed;
  state_ = state;
  copy_text(reason_, why);
  hold_here();
  if (robot_.stop_policy == StopPolicy::Limp && was_moving && bus_.health().connected) {
    bus_.set_torque(false);
    limp_ = true;
  }
  event(EventKind::Fault, now_s, "%s: %s (%s; motion.clear_fault to recover)",
        state == MotionState::EStop ? "STOP" : "FAULT", why,
        limp_ ? "torque off" : (bus_.health().connected ? "holding" : "bus down"));
  if (recorder_ != nullptr) recorder_->request_flight_dump(why);
}

void ControlLoop::arm(double now_s) {
  if (state_ != MotionState::Disarmed) {
    event(EventKind::Warning, now_s, "motion.arm ignored: %s",
          state_ == MotionState::Fault || state_ == MotionState::EStop
              ? "clear the fault first (motion.clear_fault)"
              : "already armed");
    return;
  }
  const BusResult r = bus_.set_torque(true);
  if (!r.ok()) {
    event(EventKind::Warning, now_s, "cannot arm: %s", r.message.c_str());
    return;
  }
  // Arming holds the present pose: goals are seeded from the positions just read.
  const std::span<const ServoFeedback> fb = bus_.feedback();
  for (std::size_t n = 0; n < hold_pose_.size(); ++n) hold_pose_[n] = fb[n].position_deg;
  limiter_.reset(hold_pose_);
  std::fill(hardware_reported_.begin(), hardware_reported_.end(), 0);
  limp_ = false;
  last_write_ok_s_ = now_s;
  state_ = MotionState::Armed;
  event(EventKind::Action, now_s, "armed: holding the present pose");
}

void ControlLoop::disarm(double now_s) {
  if (bus_.health().connected) bus_.set_torque(false);
  const bool latched = state_ == MotionState::Fault || state_ == MotionState::EStop;
  if (latched) {
    limp_ = true;  // still latched, now without torque
  } else {
    state_ = MotionState::Disarmed;
  }
  motion_scale_ = 0.0;
  event(EventKind::Action, now_s, "disarmed: torque off");
}

void ControlLoop::begin_blend(double now_s, double duration_s) {
  const std::span<const double> goal = limiter_.goal_deg();
  std::copy(goal.begin(), goal.end(), blend_from_.begin());
  blend_start_s_ = now_s;
  blend_duration_s_ = duration_s;
}

void ControlLoop::begin_stop(double now_s, const char* why) {
  if (state_ != MotionState::Running) return;
  state_ = MotionState::Stopping;
  copy_text(reason_, why);
  event(EventKind::Action, now_s, "stopping: %s", why);
}

void ControlLoop::handle(const Command& c, double now_s) {
  const ActionInfo& info = action_info(c.action);
  if (c.held) last_input_s_ = now_s;
  GaitRuntime& rt = gait();
  auto log_action = [&] {
    event(EventKind::Action, now_s, "%.*s", static_cast<int>(info.name.size()), info.name.data());
  };
  switch (c.action) {
    case ActionId::MotionArm:
      arm(now_s);
      break;
    case ActionId::MotionDisarm:
      disarm(now_s);
      break;
    case ActionId::MotionStart: {
      if (state_ == MotionState::Running) break;  // a repeat of a held key: the lease renewed
      if (state_ != MotionState::Armed && state_ != MotionState::Stopping) {
        event(EventKind::Warning, now_s, "motion.start ignored: %s",
              state_ == MotionState::Disarmed ? "arm first (motion.arm)"
                                              : "clear the fault first (motion.clear_fault)");
        break;
      }
      if (derate_ <= kMinDerate) {
        event(EventKind::Warning, now_s, "motion.start refused: servos too hot or loaded");
        break;
      }
      lease_required_ = c.held;
      last_input_s_ = now_s;
      if (state_ == MotionState::Armed) begin_blend(now_s, transition_s());
      state_ = MotionState::Running;
      homing_ = false;
      motion_scale_ = 1.0;
      event(EventKind::Action, now_s, "start %s%s", file_gaits_[gait_].name.c_str(),
            lease_required_ ? " (while held)" : "");
      break;
    }
    case ActionId::MotionStop:
      begin_stop(now_s, "motion.stop");
      break;
    case ActionId::MotionEstop:
      latch(MotionState::EStop, now_s, "stop key");
      break;
    case ActionId::MotionClearFault: {
      if (state_ != MotionState::Fault && state_ != MotionState::EStop) break;
      const bool torque = !limp_ && bus_.health().connected;
      state_ = torque ? MotionState::Armed : MotionState::Disarmed;
      // Whatever happened meanwhile, hold where the servos are now.
      const std::span<const ServoFeedback> fb = bus_.feedback();
      for (std::size_t n = 0; n < hold_pose_.size(); ++n) hold_pose_[n] = fb[n].position_deg;
      limiter_.reset(hold_pose_);
      std::fill(hardware_reported_.begin(), hardware_reported_.end(), 0);
      last_write_ok_s_ = now_s;
      reason_[0] = '\0';
      event(EventKind::Action, now_s, "fault cleared: %s",
            torque ? "armed, holding the present pose" : "disarmed");
      break;
    }
    case ActionId::MotionHome:
      if (state_ != MotionState::Armed) {
        event(EventKind::Warning, now_s, "motion.home ignored: only when armed and stopped");
        break;
      }
      begin_blend(now_s, transition_s());
      homing_ = true;
      log_action();
      break;
    case ActionId::GaitSelect:
    case ActionId::GaitNext:
    case ActionId::GaitPrev: {
      std::size_t next = gait_;
      const std::size_t count = runtime_.size();
      if (c.action == ActionId::GaitSelect) {
        next = gait_index(c.text_view());
        if (next >= count) {
          event(EventKind::Warning, now_s, "no gait named '%s'", c.text.data());
          break;
        }
      } else if (count > 0) {
        next = c.action == ActionId::GaitNext ? (gait_ + 1) % count : (gait_ + count - 1) % count;
      }
      if (next == gait_) break;
      gait_ = next;
      if (state_ == MotionState::Running || state_ == MotionState::Stopping) {
        begin_blend(now_s, transition_s());
      }
      event(EventKind::Action, now_s, "gait %s", file_gaits_[gait_].name.c_str());
      break;
    }
    case ActionId::GaitSet:
    case ActionId::GaitIncrease:
    case ActionId::GaitDecrease: {
      const std::string_view path = c.text_view();
      std::size_t i = 0;
      while (i < rt.paths.size() && rt.paths[i] != path) ++i;
      if (i == rt.paths.size()) {
        event(EventKind::Warning, now_s, "%s has no parameter '%s'",
              file_gaits_[gait_].name.c_str(), c.text.data());
        break;
      }
      const ParamRange& range = rt.params[i].range;
      double wanted = c.action == ActionId::GaitSet        ? c.value
                      : c.action == ActionId::GaitIncrease ? rt.targets[i] + range.step
                                                           : rt.targets[i] - range.step;
      const double clamped = clamp_to_range(wanted, range);
      if (clamped != wanted) {
        event(EventKind::Warning, now_s, "%s %.3g is outside [%g, %g]: %g", c.text.data(), wanted,
              range.min, range.max, clamped);
      }
      event(EventKind::Action, now_s, "%s %g -> %g", c.text.data(), rt.targets[i], clamped);
      rt.targets[i] = clamped;
      break;
    }
    case ActionId::GaitReverse:
      clock_.reverse();
      event(EventKind::Action, now_s, "direction %s",
            clock_.direction() > 0 ? "forward" : "reverse");
      break;
    case ActionId::GaitFaster:
    case ActionId::GaitSlower: {
      const double factor =
          c.action == ActionId::GaitFaster ? config_.speed_step : 1.0 / config_.speed_step;
      clock_.set_speed(std::clamp(clock_.speed() * factor, config_.min_speed, config_.max_speed));
      event(EventKind::Action, now_s, "speed x%.2f", clock_.speed());
      break;
    }
    case ActionId::SteerLeft:
    case ActionId::SteerRight:
    case ActionId::SteerCenter: {
      // Steering bends the body into an arc: the lateral offset.
      std::size_t i = 0;
      while (i < rt.paths.size() && rt.paths[i] != "lateral.offset_deg") ++i;
      if (i == rt.paths.size()) break;
      const ParamRange& range = rt.params[i].range;
      const double file_value = file_gaits_[gait_].axis(Axis::Lateral).offset_deg;
      const double wanted = c.action == ActionId::SteerCenter ? file_value
                            : c.action == ActionId::SteerLeft ? rt.targets[i] + range.step
                                                              : rt.targets[i] - range.step;
      rt.targets[i] = clamp_to_range(wanted, range);
      event(EventKind::Action, now_s, "steer: lateral offset %g", rt.targets[i]);
      break;
    }
    case ActionId::BodySwapAxes:
      orientation_ =
          orientation_ == Orientation::Upright ? Orientation::OnSide : Orientation::Upright;
      if (state_ == MotionState::Running) begin_blend(now_s, transition_s());
      event(EventKind::Action, now_s, "robot %s",
            orientation_ == Orientation::OnSide ? "on its side: axes swapped" : "upright");
      break;
    case ActionId::ServoReboot: {
      std::size_t m = 0;
      while (m < robot_.module_count() && robot_.modules[m].servo_id != c.servo_id) ++m;
      if (m == robot_.module_count()) {
        event(EventKind::Warning, now_s, "servo.reboot: no servo with id %d", c.servo_id);
        break;
      }
      if (state_ == MotionState::Running || state_ == MotionState::Stopping) {
        event(EventKind::Warning, now_s, "servo.reboot ignored: stop the gait first");
        break;
      }
      const BusResult r = bus_.reboot(m);
      event(r.ok() ? EventKind::Action : EventKind::Warning, now_s, "servo %d rebooted%s%s",
            c.servo_id, r.ok() ? ": settings re-applied, goal = present" : ": ", r.message.c_str());
      // Its torque is off now: the whole robot goes back to observing until the operator arms.
      if (state_ == MotionState::Armed) {
        bus_.set_torque(false);
        state_ = MotionState::Disarmed;
        event(EventKind::Info, now_s, "disarmed after the reboot: arm again to hold");
      }
      hardware_reported_[m] = 0;
      break;
    }
    case ActionId::RecordMark:
      event(EventKind::Mark, now_s, "%s", c.text.data());
      break;
    case ActionId::AppQuit:
      log_action();
      request_quit();
      break;
    case ActionId::UiHelp:
    case ActionId::UiGaitPicker:
    case ActionId::UiParamNext:
    case ActionId::UiParamPrev:
    case ActionId::UiParamIncrease:
    case ActionId::UiParamDecrease:
    case ActionId::UiScrollUp:
    case ActionId::UiScrollDown:
      break;  // the console's own: nothing for the robot
  }
}

void ControlLoop::supervise(double now_s, double period_s) {
  const std::span<const ServoFeedback> fb = bus_.feedback();
  const bool torque = torque_on_state();

  // Hardware errors: the firmware has cut (or is about to cut) that servo's torque.
  for (std::size_t n = 0; n < fb.size(); ++n) {
    const bool bad = fb[n].alert || fb[n].hardware_error != 0;
    if (!bad || hardware_reported_[n]) continue;
    hardware_reported_[n] = 1;
    char why[ControlEvent::kTextCapacity];
    std::snprintf(why, sizeof why,
                  "servo id %d (module %zu) hardware error 0x%02x: reboot it "
                  "with servo.reboot %d",
                  robot_.modules[n].servo_id, n, fb[n].hardware_error, robot_.modules[n].servo_id);
    if (torque && state_ != MotionState::Fault && state_ != MotionState::EStop) {
      latch(MotionState::Fault, now_s, why);
    } else {
      event(EventKind::Warning, now_s, "%s", why);
    }
  }

  // Stale feedback while torque is on: the robot is moving blind.
  if (torque && state_ != MotionState::Fault && state_ != MotionState::EStop) {
    for (std::size_t n = 0; n < fb.size(); ++n) {
      const double age = now_s - fb[n].last_ok_s;
      if (!fb[n].stale || age <= config_.stale_timeout_s) continue;
      char why[ControlEvent::kTextCapacity];
      std::snprintf(why, sizeof why, "no feedback from servo id %d (module %zu) for %.0f ms",
                    robot_.modules[n].servo_id, n, age * 1e3);
      latch(MotionState::Fault, now_s, why);
      break;
    }
  }

  // Thermal and current protection: warn, derate the amplitude, stop before the firmware does.
  const double limit_c = robot_.temperature_limit_c;
  const double limit_ma = robot_.current_limit_ma;
  double hottest = -1e9, most_current = 0.0;
  std::size_t hottest_module = 0, current_module = 0;
  const double alpha = std::min(1.0, period_s / config_.current_filter_s);
  for (std::size_t n = 0; n < fb.size(); ++n) {
    if (fb[n].stale) continue;
    current_filtered_[n] += alpha * (std::abs(fb[n].current_ma) - current_filtered_[n]);
    if (fb[n].temperature_c > hottest) {
      hottest = fb[n].temperature_c;
      hottest_module = n;
    }
    if (current_filtered_[n] > most_current) {
      most_current = current_filtered_[n];
      current_module = n;
    }
  }
  const bool hot = hottest >= limit_c - kWarnBelowLimitC;
  const bool loaded = most_current >= kCurrentWarnShare * limit_ma;
  if (hot && !thermal_warned_) {
    event(EventKind::Warning, now_s, "module %zu at %.0f C (limit %.0f C): derating the gait",
          hottest_module, hottest, limit_c);
  }
  if (loaded && !current_warned_) {
    event(EventKind::Warning, now_s, "module %zu draws %.0f mA (limit %.0f mA): derating",
          current_module, most_current, limit_ma);
  }
  thermal_warned_ = hot;
  current_warned_ = loaded;
  const double wanted =
      std::min(derate_between(hottest, limit_c - kWarnBelowLimitC, limit_c - kStopBelowLimitC),
               derate_between(most_current, kCurrentWarnShare * limit_ma, limit_ma));
  const double max_change = kDerateSlewPerS * period_s;
  derate_ = wanted < derate_ ? std::max(wanted, derate_ - max_change)
                             : std::min(wanted, derate_ + max_change);
  if (state_ == MotionState::Running &&
      (hottest >= limit_c - kStopBelowLimitC || most_current >= limit_ma)) {
    char why[ControlEvent::kTextCapacity];
    if (hottest >= limit_c - kStopBelowLimitC) {
      std::snprintf(why, sizeof why,
                    "module %zu at %.0f C: stopping before the firmware cuts "
                    "torque",
                    hottest_module, hottest);
    } else {
      std::snprintf(why, sizeof why, "module %zu draws %.0f mA: stopping", current_module,
                    most_current);
    }
    begin_stop(now_s, why);
  }

  // The operator-input lease: motion started by a held key lasts only while it is held.
  if (state_ == MotionState::Running && lease_required_ &&
      now_s - last_input_s_ > config_.input_lease_s) {
    begin_stop(now_s, "input lease expired (no operator input)");
  }

  // A stop that has brought the gait to rest becomes a hold.
  if (state_ == MotionState::Stopping && motion_scale_ <= 0.0) {
    state_ = MotionState::Armed;
    const std::span<const double> goal = limiter_.goal_deg();
    std::copy(goal.begin(), goal.end(), hold_pose_.begin());
    event(EventKind::Info, now_s, "at rest: holding");
  }
}

void ControlLoop::compute_targets(double now_s, double period_s) {
  GaitRuntime& rt = gait();
  // Live edits ramp toward their targets: a parameter never steps.
  for (std::size_t i = 0; i < rt.params.size(); ++i) {
    const ParamRange& r = rt.params[i].range;
    const double max_step = config_.param_slew_ranges_per_s * (r.max - r.min) * period_s;
    double& v = *rt.params[i].value;
    v += std::clamp(rt.targets[i] - v, -max_step, max_step);
  }

  if (state_ == MotionState::Running || state_ == MotionState::Stopping) {
    if (state_ == MotionState::Stopping) {
      motion_scale_ = std::max(0.0, motion_scale_ - period_s / config_.stop_ramp_s);
    }
    clock_.advance(period_s * motion_scale_);
    sampler_.sample(rt.working, clock_.time_s(), orientation_, frame_, derate_);
    std::copy(frame_.desired_deg.begin(), frame_.desired_deg.end(), target_.begin());
  } else if (state_ == MotionState::Armed && homing_) {
    std::fill(target_.begin(), target_.end(), 0.0);
  } else {
    std::copy(hold_pose_.begin(), hold_pose_.end(), target_.begin());
  }

  // Blend from the captured pose into the target, so a start, a switch or homing never jumps.
  if (blend_duration_s_ > 0.0) {
    const double s = smoothstep((now_s - blend_start_s_) / blend_duration_s_);
    for (std::size_t n = 0; n < target_.size(); ++n) {
      target_[n] = blend_from_[n] + (target_[n] - blend_from_[n]) * s;
    }
    if (s >= 1.0) {
      blend_duration_s_ = 0.0;
      if (homing_) {
        homing_ = false;
        std::fill(hold_pose_.begin(), hold_pose_.end(), 0.0);
        event(EventKind::Info, now_s, "home: holding the straight pose");
      }
    }
  }
}

void ControlLoop::write_goals(double now_s) {
  if (!torque_on_state()) return;
  const BusResult w = bus_.write_goals(limiter_.goal_deg());
  if (w.ok()) {
    last_write_ok_s_ = now_s;
  } else if (state_ != MotionState::Fault && state_ != MotionState::EStop) {
    latch(MotionState::Fault, now_s, w.message.empty() ? "goal write failed" : w.message.c_str());
  }
  if (now_s - last_write_ok_s_ > config_.write_timeout_s && state_ != MotionState::Fault &&
      state_ != MotionState::EStop) {
    latch(MotionState::Fault, now_s, "no successful goal write for 100 ms");
  }
}

void ControlLoop::tick(double now_s, double period_s, double late_s) {
  if (!started_) {
    start_s_ = now_s;
    started_ = true;
  }
  // The stop comes before anything else, even before reading the bus.
  if (estop_requested_.exchange(false, std::memory_order_acq_rel) && state_ != MotionState::EStop) {
    latch(MotionState::EStop, now_s, "stop requested");
  }
  const double run_s = now_s - start_s_;
  while (next_step_ < script_.size() && script_[next_step_].at_s <= run_s + 1e-9) {
    handle(script_[next_step_++].command, now_s);
  }
  while (const std::optional<Command> c = commands_.pop()) handle(*c, now_s);

  const BusResult read = bus_.read_feedback(now_s);
  if (read.status == BusStatus::Fault) {
    if (state_ != MotionState::Fault && state_ != MotionState::Disarmed) {
      latch(MotionState::Fault, now_s, "bus fault: serial adapter unplugged or failing");
    } else if (state_ == MotionState::Disarmed && !bus_fault_reported_) {
      // Observing only: nothing to stop, but say so once.
      event(EventKind::Warning, now_s, "bus fault: %s", read.message.c_str());
    }
    bus_fault_reported_ = true;
    if (bus_.try_reconnect(now_s)) {
      // Back, but everything it knew is stale: observe only until the operator arms again.
      state_ = MotionState::Disarmed;
      limp_ = false;
      bus_fault_reported_ = false;
      reason_[0] = '\0';
      event(EventKind::Info, now_s, "bus reconnected: disarmed, re-seeding from the servos");
      bus_.read_feedback(now_s);
    }
  } else {
    supervise(now_s, period_s);
  }

  compute_targets(now_s, period_s);
  if (torque_on_state() && state_ != MotionState::Fault && state_ != MotionState::EStop) {
    limiter_.step(target_, period_s);
  } else if (!torque_on_state()) {
    // Observing (or limp): the goal follows the servos, so arming never jumps.
    const std::span<const ServoFeedback> fb = bus_.feedback();
    for (std::size_t n = 0; n < target_.size(); ++n) target_[n] = fb[n].position_deg;
    limiter_.reset(target_);
  }
  write_goals(now_s);
  publish(now_s, late_s);
  ++tick_;
}

void ControlLoop::publish(double now_s, double late_s) {
  // Timing statistics: a ring of recent lateness values; percentiles once per second.
  late_history_[late_count_ % late_history_.size()] = late_s;
  ++late_count_;
  if (last_tick_s_ >= 0.0 && now_s > last_tick_s_) {
    // Average the interval, then invert: averaging 1/dt would let one late tick followed by an
    // early one read as a burst of speed.
    const double dt = now_s - last_tick_s_;
    mean_interval_s_ = mean_interval_s_ == 0.0 ? dt : mean_interval_s_ * 0.95 + dt * 0.05;
    measured_rate_hz_ = 1.0 / mean_interval_s_;
  }
  last_tick_s_ = now_s;
  LoopSnapshot& s = snapshot_;
  if (late_count_ % 100 == 1) {
    std::array<double, 512> sorted = late_history_;
    const std::size_t n = std::min(late_count_, sorted.size());
    std::sort(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n));
    s.jitter_p50_s = sorted[n / 2];
    s.jitter_p99_s = sorted[std::min(n - 1, n * 99 / 100)];
    s.jitter_max_s = sorted[n - 1];
  }

  const GaitRuntime& rt = runtime_[gait_];
  s.t_s = now_s - start_s_;
  s.tick = tick_;
  s.state = state_;
  s.reason = reason_;
  s.gait = gait_;
  s.gait_time_s = clock_.time_s();
  const double temporal = rt.working.axis(Axis::Vertical).base.temporal_freq_deg_s;
  s.gait_phase_deg = std::fmod(std::fmod(temporal * clock_.time_s(), 360.0) + 360.0, 360.0);
  s.speed = clock_.speed();
  s.direction = clock_.direction();
  s.on_side = orientation_ == Orientation::OnSide;
  s.blending = blend_duration_s_ > 0.0;
  s.param_count = rt.params.size();
  for (std::size_t i = 0; i < rt.params.size() && i < s.param_value.size(); ++i) {
    s.param_value[i] = *rt.params[i].value;
    s.param_target[i] = rt.targets[i];
  }
  std::copy(target_.begin(), target_.end(), s.desired_deg.begin());
  const std::span<const double> goal = limiter_.goal_deg();
  std::copy(goal.begin(), goal.end(), s.goal_deg.begin());
  const std::span<const ServoFeedback> fb = bus_.feedback();
  std::copy(fb.begin(), fb.end(), s.feedback.begin());
  const std::span<const std::uint8_t> clamps = limiter_.clamps();
  std::copy(clamps.begin(), clamps.end(), s.clamp_bits.begin());
  s.lease_required = lease_required_ && state_ == MotionState::Running;
  s.lease_left_s = std::max(0.0, config_.input_lease_s - (now_s - last_input_s_));
  s.feedback_ok =
      std::none_of(fb.begin(), fb.end(), [](const ServoFeedback& f) { return f.stale; });
  s.torque_on = torque_on_state();
  s.clamp_count = limiter_.clamp_count();
  s.derate = derate_;
  s.thermal_warning = thermal_warned_;
  s.current_warning = current_warned_;
  s.measured_rate_hz = measured_rate_hz_;
  s.overruns = overruns_;
  s.bus = bus_.health();
  // Rates over about a second: what the bus is doing now, not since start.
  const std::uint64_t errors = s.bus.timeouts + s.bus.crc_errors + s.bus.faults;
  const double window = now_s - bus_window_start_s_;
  if (window >= 1.0) {
    s.bus_replies_per_s = static_cast<double>(s.bus.replies - bus_replies_at_window_) / window;
    s.bus_errors_per_s = static_cast<double>(errors - bus_errors_at_window_) / window;
    bus_window_start_s_ = now_s;
    bus_replies_at_window_ = s.bus.replies;
    bus_errors_at_window_ = errors;
  }
  snapshots_.back() = s;
  snapshots_.publish();

  if (recorder_ != nullptr) {
    TickRecord& r = record_;
    r.t_s = s.t_s;
    r.tick = tick_;
    r.state = state_;
    r.gait = static_cast<std::uint16_t>(gait_);
    r.gait_time_s = clock_.time_s();
    r.speed = clock_.speed();
    r.direction = static_cast<std::int8_t>(clock_.direction());
    r.on_side = s.on_side;
    r.late_s = late_s;
    r.overruns = overruns_;
    r.param_count = rt.params.size();
    for (std::size_t i = 0; i < r.param_count; ++i) r.params[i] = *rt.params[i].value;
    for (std::size_t n = 0; n < r.modules(); ++n) {
      r.desired_deg[n] = target_[n];
      r.goal_deg[n] = goal[n];
      r.present_deg[n] = fb[n].position_deg;
      r.current_ma[n] = fb[n].current_ma;
      r.temperature_c[n] = fb[n].temperature_c;
      r.error_bits[n] = fb[n].hardware_error;
      r.stale[n] = fb[n].stale ? 1 : 0;
      r.clamp_bits[n] = clamps[n];
    }
    if (!recorder_->record(r) && (recorder_->dropped() == 1)) {
      event(EventKind::Fault, now_s, "recorder cannot keep up: ticks are being lost");
    }
  }
}

std::uint64_t ControlLoop::run(const std::atomic<bool>& keep_going) {
  using Clock = std::chrono::steady_clock;
  const double period_s = 1.0 / config_.rate_hz;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  const auto epoch = Clock::now();
  auto seconds = [&](Clock::time_point t) {
    return std::chrono::duration<double>(t - epoch).count();
  };
  auto deadline = epoch;
  const std::uint64_t first = tick_;
  bool stopping_for_quit = false;
  while (true) {
    std::this_thread::sleep_until(deadline);
    const auto now = Clock::now();
    const double late = seconds(now) - seconds(deadline);
    if (late > period_s) {
      // A missed deadline is counted and skipped, never made up in a burst.
      ++overruns_;
      deadline = now;
    }
    tick(seconds(now), period_s, late);
    deadline += period;
    const bool asked = quit_requested() || !keep_going.load(std::memory_order_acquire);
    if (asked && !stopping_for_quit) {
      stopping_for_quit = true;
      // Quitting stops as the stop policy says; it does not wait for a ramp.
      if (state_ != MotionState::Disarmed && state_ != MotionState::Fault &&
          state_ != MotionState::EStop) {
        latch(MotionState::EStop, seconds(Clock::now()), "console quitting");
      }
      tick(seconds(Clock::now()), period_s, 0.0);  // the stop frame
      break;
    }
  }
  return tick_ - first;
}

}  // namespace snake
