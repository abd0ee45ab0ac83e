// The operator's hands on a keyframe sequence: its gates (next, back, pause), abandoning it, and
// jogging one joint to shape a pose for teach-in.
#include <algorithm>

#include "snake/control/control_core.hpp"

namespace snake {

void ControlCore::handle_gate(const Command& c) {
  const char* name = action_info(c.action).name.data();
  MotionSource& src = selected_source();
  if (!src.sequence_status().active) {
    events_.add(EventKind::Warning, "%s ignored: %.*s is not a sequence", name,
                static_cast<int>(src.name().size()), src.name().data());
    return;
  }
  if (state_ != MotionState::Running) {
    events_.add(EventKind::Warning, "%s ignored: the sequence is not running (motion.start)", name);
    return;
  }
  const SequenceGate gate = c.action == ActionId::SequenceNext   ? SequenceGate::Next
                            : c.action == ActionId::SequenceBack ? SequenceGate::Back
                                                                 : SequenceGate::Pause;
  const GateOutcome outcome = src.sequence_gate(gate);
  if (!outcome.done) {
    events_.add(EventKind::Warning, "%s refused: %s", name, outcome.why);
    return;
  }
  // The phase it goes on to is logged by watch_sequence().
  events_.add(EventKind::Action, "%s: %s", name, sequence_mode_name(src.sequence_status().mode));
}

void ControlCore::handle_abort(const Command& c) {
  MotionSource& src = selected_source();
  if (!src.sequence_status().active) {
    events_.add(EventKind::Warning, "sequence.abort ignored: %.*s is not a sequence",
                static_cast<int>(src.name().size()), src.name().data());
    return;
  }
  restart_on_start_ = true;  // whatever happens now, the next start begins at the beginning
  const bool home = c.text_view() == "home";
  if (latched() || state_ == MotionState::Disarmed) {
    events_.add(EventKind::Action, "sequence.abort: the next start begins it again");
    return;
  }
  if (home) {
    // From wherever the body is, straight to the straight pose; the limiter keeps the joints
    // within their speed and acceleration on the way.
    state_ = MotionState::Armed;
    motion_scale_ = 0.0;
    lease_required_ = false;
    setpoints_.blend_from(limiter_.goal_deg(), transition_s(), true);
    events_.add(EventKind::Action, "sequence.abort: moving home");
    return;
  }
  if (moving()) {
    begin_stop("sequence.abort");
  } else {
    events_.add(EventKind::Action, "sequence.abort: holding; the next start begins it again");
  }
}

void ControlCore::handle_jog(const Command& c) {
  const std::optional<std::size_t> m = servo_module(c);
  if (!m) return;
  const char* name = action_info(c.action).name.data();
  if (state_ != MotionState::Armed || setpoints_.blending()) {
    events_.add(EventKind::Warning, "%s ignored: %s", name,
                state_ == MotionState::Armed ? "wait until the blend has finished"
                : moving()                   ? "stop the motion first"
                                             : "arm first (motion.arm)");
    return;
  }
  if (torque_expected_[*m] == 0) {
    ServoName w{};
    events_.add(EventKind::Warning, "%s ignored: %s has no torque", name, who(*m, w));
    return;
  }
  const std::span<const double> held = setpoints_.hold_pose();
  jog_pose_.assign(held.begin(), held.end());  // sized at construction: no allocation
  const ModuleSpec& spec = robot_.modules[*m];
  const double step =
      c.action == ActionId::ServoJogUp ? config_.jog_step_deg : -config_.jog_step_deg;
  const double wanted = std::clamp(jog_pose_[*m] + step, spec.min_deg, spec.max_deg);
  ServoName w{};
  if (wanted == jog_pose_[*m]) {
    events_.add(EventKind::Warning, "%s: %s is at its limit (%g deg)", name, who(*m, w), wanted);
    return;
  }
  jog_pose_[*m] = wanted;
  setpoints_.hold(jog_pose_);  // the limiter walks the goal there at the joint's speed
  events_.add(EventKind::Action, "%s: %s to %g deg", name, who(*m, w), wanted);
}

std::unique_ptr<MotionSource> ControlCore::replace_source(std::size_t index,
                                                          std::unique_ptr<MotionSource> next) {
  next->restart();
  sources_[index].swap(next);
  if (index == selected_) restart_on_start_ = false;  // already at its beginning
  return next;
}

void ControlCore::watch_sequence() {
  if (state_ != MotionState::Running && state_ != MotionState::Stopping) {
    seen_phase_ = -1;
    seen_waiting_ = false;
    return;
  }
  const SequenceStatus s = selected_source().sequence_status();
  if (s.active) {
    const bool waiting = s.mode == SequenceMode::Waiting;
    if (static_cast<int>(s.phase) != seen_phase_ && s.mode != SequenceMode::Done) {
      events_.add(EventKind::Info, "%.*s: phase %u/%u %s",
                  static_cast<int>(selected_source().name().size()),
                  selected_source().name().data(), s.phase + 1U,
                  static_cast<unsigned>(s.phase_count), s.phase_name.data());
    }
    if (waiting && !seen_waiting_) {
      events_.add(EventKind::Info, "%.*s: waiting for you at phase %u/%u %s (sequence.next)",
                  static_cast<int>(selected_source().name().size()),
                  selected_source().name().data(), s.phase + 1U,
                  static_cast<unsigned>(s.phase_count), s.phase_name.data());
    }
    seen_phase_ = s.phase;
    seen_waiting_ = waiting;
  }
  // Any source may end (a sequence past its last phase, a replay at its last row): the loop
  // ramps to rest and holds, and the next start begins it again.
  if (state_ == MotionState::Running && selected_source().finished()) {
    restart_on_start_ = true;
    begin_stop(s.active ? "sequence done" : "played to its end");
  }
}

}  // namespace snake
