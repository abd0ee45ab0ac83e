// ControlCore's handling of operator commands (one action each); the state machine is in
// control_core.cpp.
#include <algorithm>
#include <cmath>

#include "snake/control/control_core.hpp"
#include "snake/gait/gait_params.hpp"

namespace snake {

void ControlCore::select_source(std::size_t next) {
  if (next == selected_) return;
  const bool was_moving = moving();
  selected_ = next;
  if (was_moving) {
    // The new gait starts at its own beginning, blended in from wherever the body is now.
    selected_source().restart();
    setpoints_.blend_from(limiter_.goal_deg(), transition_s());
  }
  events_.add(EventKind::Action, "gait %.*s", static_cast<int>(selected_source().name().size()),
              selected_source().name().data());
}

void ControlCore::handle_edit(const Command& c) {
  MotionSource& src = selected_source();
  const std::string_view path = c.text_view();
  const std::size_t i = src.find_param(path);
  if (i == src.param_count()) {
    events_.add(EventKind::Warning, "%.*s has no parameter '%s'",
                static_cast<int>(src.name().size()), src.name().data(), c.text.data());
    return;
  }
  const MotionParam p = src.param(i);
  const double wanted = c.action == ActionId::GaitSet        ? c.value
                        : c.action == ActionId::GaitIncrease ? p.target + p.range.step
                                                             : p.target - p.range.step;
  if (!std::isfinite(wanted)) {
    events_.add(EventKind::Warning, "%s: %g is not a number: refused, %g kept", c.text.data(),
                wanted, p.target);
    return;
  }
  const double clamped = clamp_to_range(wanted, p.range);
  if (clamped != wanted) {
    events_.add(EventKind::Warning, "%s %.3g is outside [%g, %g]: %g", c.text.data(), wanted,
                p.range.min, p.range.max, clamped);
  }
  src.set_param_target(i, clamped);
  if (src.param(i).target != clamped) {
    // A sequence refuses a value at which one of its keyframe expressions is not finite.
    events_.add(EventKind::Warning,
                "%s %g refused: a keyframe of %.*s is not defined there; %g kept", c.text.data(),
                clamped, static_cast<int>(src.name().size()), src.name().data(),
                src.param(i).target);
    return;
  }
  events_.add(EventKind::Action, "%s %g -> %g", c.text.data(), p.target, clamped);
  if (src.sequence_status().active) {
    const SequenceStatus s = src.sequence_status();
    if (s.mode != SequenceMode::Waiting && s.mode != SequenceMode::Paused &&
        s.mode != SequenceMode::Done && src.param(i).value != clamped) {
      events_.add(EventKind::Info, "%s: takes effect at the next phase", c.text.data());
    }
  }
}

void ControlCore::handle_steer(const Command& c) {
  // Steering bends the body into an arc: the lateral offset.
  MotionSource& src = selected_source();
  const std::size_t i = src.find_param("lateral.offset_deg");
  if (i == src.param_count()) return;
  const MotionParam p = src.param(i);
  const double wanted = c.action == ActionId::SteerCenter ? src.file_value(i)
                        : c.action == ActionId::SteerLeft ? p.target + p.range.step
                                                          : p.target - p.range.step;
  const double clamped = clamp_to_range(wanted, p.range);
  src.set_param_target(i, clamped);
  events_.add(EventKind::Action, "steer: lateral offset %g", clamped);
}

void ControlCore::handle_reboot(const Command& c) {
  const std::optional<std::size_t> m = servo_module(c);
  if (!m) return;
  if (moving()) {
    events_.add(EventKind::Warning, "servo.reboot ignored: stop the gait first");
    return;
  }
  requests_.reboot = *m;
}

void ControlCore::handle_release(const Command& c, const TickInput& in) {
  // Only letting go of the key that holds motion ends it (a held steer key released while `w`
  // is still down does not); a gait started by a toggle does not depend on any key.
  if (c.action != ActionId::MotionStart || state_ != MotionState::Running || !lease_required_) {
    return;
  }
  lease_until_s_ = in.now_s;
  begin_stop("motion.start released (key let go)");
}

void ControlCore::handle(const Command& c, const TickInput& in) {
  if (c.released) {
    handle_release(c, in);  // a release is not a press: the action itself does not run
    return;
  }
  if (c.held) renew_lease(in.now_s, config_.input_lease_s);
  switch (c.action) {
    case ActionId::MotionArm:
      arm(in);
      break;
    case ActionId::MotionDisarm:
      disarm();
      break;
    case ActionId::MotionStart: {
      if (state_ == MotionState::Running) break;  // a repeat of a held key: the lease renewed
      if (state_ != MotionState::Armed && state_ != MotionState::Stopping) {
        events_.add(EventKind::Warning, "motion.start ignored: %s",
                    state_ == MotionState::Disarmed ? "arm first (motion.arm)"
                                                    : "clear the fault first (motion.clear_fault)");
        break;
      }
      if (supervisor_.refuses_start()) {
        events_.add(EventKind::Warning, "motion.start refused: servos too hot or loaded");
        break;
      }
      // (Arming in this same tick puts torque on every servo: nothing is left limp.)
      if (const auto limp = std::find(torque_expected_.begin(), torque_expected_.end(), 0);
          limp != torque_expected_.end() && !requests_.torque.value_or(false)) {
        // A gait on a robot with a limp joint is not what "armed" promises.
        const int id =
            robot_.modules[static_cast<std::size_t>(limp - torque_expected_.begin())].servo_id;
        events_.add(EventKind::Warning,
                    "motion.start refused: servo id %d has no torque (servo.torque %d, or "
                    "motion.arm for every servo)",
                    id, id);
        break;
      }
      if (sources_.empty()) break;
      lease_required_ = c.held;
      // The press that starts held motion gets the first lease, which covers the keyboard's
      // delay before auto-repeat; the repeats then renew the normal one.
      lease_until_s_ = in.now_s + std::max(config_.input_first_lease_s, config_.input_lease_s);
      if (restart_on_start_ || selected_source().finished()) {
        // A sequence abandoned or played to its end begins again: resuming it would hold still.
        selected_source().restart();
        restart_on_start_ = false;
        if (state_ == MotionState::Stopping)
          setpoints_.blend_from(limiter_.goal_deg(), transition_s());
      }
      if (state_ == MotionState::Armed) {
        setpoints_.blend_from(limiter_.goal_deg(), transition_s());
      }
      state_ = MotionState::Running;
      motion_scale_ = 1.0;
      events_.add(EventKind::Action, "start %.*s%s",
                  static_cast<int>(selected_source().name().size()),
                  selected_source().name().data(), lease_required_ ? " (while held)" : "");
      break;
    }
    case ActionId::MotionStop:
      begin_stop("motion.stop");
      break;
    case ActionId::MotionEstop:
      latch(MotionState::EStop, "stop key");
      break;
    case ActionId::MotionClearFault:
      clear_fault(in);
      break;
    case ActionId::MotionHome:
      if (state_ != MotionState::Armed) {
        events_.add(EventKind::Warning, "motion.home ignored: only when armed and stopped");
        break;
      }
      setpoints_.blend_from(limiter_.goal_deg(), transition_s(), true);
      events_.add(EventKind::Action, "motion.home");
      break;
    case ActionId::GaitSelect: {
      const std::size_t next = source_index(c.text_view());
      if (next >= sources_.size()) {
        events_.add(EventKind::Warning, "no gait named '%s'", c.text.data());
        break;
      }
      select_source(next);
      break;
    }
    case ActionId::GaitNext:
    case ActionId::GaitPrev: {
      // Within the selected source's kind: stepping through gaits (the pad's d-pad while one
      // runs) never lands on a sequence's first keyframe, nor a sequence on a gait. Sources of
      // one kind are consecutive (gaits, then sequences).
      if (sources_.empty()) break;
      const std::string_view kind = selected_source().kind();
      std::size_t first = selected_;
      while (first > 0 && sources_[first - 1]->kind() == kind) --first;
      std::size_t end = selected_ + 1;
      while (end < sources_.size() && sources_[end]->kind() == kind) ++end;
      const std::size_t count = end - first;
      const std::size_t at = selected_ - first;
      select_source(first +
                    (c.action == ActionId::GaitNext ? (at + 1) % count : (at + count - 1) % count));
      break;
    }
    case ActionId::GaitSet:
    case ActionId::GaitIncrease:
    case ActionId::GaitDecrease:
      if (!sources_.empty()) handle_edit(c);
      break;
    case ActionId::GaitReverse:
      direction_ = -direction_;
      events_.add(EventKind::Action, "direction %s", direction_ > 0 ? "forward" : "reverse");
      break;
    case ActionId::GaitFaster:
    case ActionId::GaitSlower: {
      const double factor =
          c.action == ActionId::GaitFaster ? config_.speed_step : 1.0 / config_.speed_step;
      speed_ = std::clamp(speed_ * factor, config_.min_speed, config_.max_speed);
      events_.add(EventKind::Action, "speed x%.2f", speed_);
      break;
    }
    case ActionId::SteerLeft:
    case ActionId::SteerRight:
    case ActionId::SteerCenter:
      if (!sources_.empty()) handle_steer(c);
      break;
    case ActionId::BodySwapAxes:
      orientation_ =
          orientation_ == Orientation::Upright ? Orientation::OnSide : Orientation::Upright;
      if (state_ == MotionState::Running) {
        setpoints_.blend_from(limiter_.goal_deg(), transition_s());
      }
      events_.add(EventKind::Action, "robot %s",
                  orientation_ == Orientation::OnSide ? "on its side: axes swapped" : "upright");
      break;
    case ActionId::ServoReboot:
      handle_reboot(c);
      break;
    case ActionId::ServoPing:
    case ActionId::ServoLed:
    case ActionId::ServoTorque:
    case ActionId::ServoInspect:
      handle_servo(c, in);
      break;
    case ActionId::ServoJogUp:
    case ActionId::ServoJogDown:
      handle_jog(c);
      break;
    case ActionId::SequenceNext:
    case ActionId::SequenceBack:
    case ActionId::SequencePause:
      if (!sources_.empty()) handle_gate(c);
      break;
    case ActionId::SequenceAbort:
      if (!sources_.empty()) handle_abort(c);
      break;
    case ActionId::RecordMark:
      events_.add(EventKind::Mark, "%s", c.text.data());
      break;
    case ActionId::AppQuit:
      events_.add(EventKind::Action, "app.quit");
      quit_requested_ = true;
      break;
    case ActionId::UiHelp:
    case ActionId::UiGaitPicker:
    case ActionId::UiParamNext:
    case ActionId::UiParamPrev:
    case ActionId::UiParamIncrease:
    case ActionId::UiParamDecrease:
    case ActionId::UiScrollUp:
    case ActionId::UiScrollDown:
    case ActionId::UiServoPrev:
    case ActionId::UiServoNext:
    case ActionId::UiServoDetail:
    case ActionId::UiLog:
    case ActionId::UiMark:
    case ActionId::UiInputTester:
    case ActionId::UiTeach:
    case ActionId::UiWorld:
    case ActionId::UiPlot:
    case ActionId::UiPlotSignal:
    case ActionId::UiPlotScale:
    case ActionId::UiPlotSpan:
    case ActionId::ReplayPlayPause:
    case ActionId::ReplayStepBack:
    case ActionId::ReplayStepForward:
    case ActionId::ReplaySlower:
    case ActionId::ReplayFaster:
    case ActionId::ReplayRewind:
    case ActionId::ReplaySkip:
    case ActionId::ReplayPrevEvent:
    case ActionId::ReplayNextEvent:
    case ActionId::ReplaySeek:
    case ActionId::GaitSave:
      break;  // the console's own: nothing for the robot
  }
}

}  // namespace snake
