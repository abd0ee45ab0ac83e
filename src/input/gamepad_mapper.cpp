// Turns polled gamepad samples into operator commands: edges, the leading pad, the deadman, axes.
#include "snake/input/gamepad_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace snake {
namespace {

bool in_layer(PadLayer binding, PadLayer layer) {
  return binding == PadLayer::Both || binding == layer;
}

Command simple(ActionId id) {
  Command c;
  c.action = id;
  return c;
}

/// The pair of actions an axis steps: the first for positive values.
std::pair<ActionId, ActionId> axis_actions(AxisControl control) {
  switch (control) {
    case AxisControl::Speed:
      return {ActionId::GaitFaster, ActionId::GaitSlower};
    case AxisControl::Steer:
      return {ActionId::SteerRight, ActionId::SteerLeft};
    case AxisControl::Param:
      break;
  }
  return {ActionId::UiParamIncrease, ActionId::UiParamDecrease};
}

}  // namespace

double shape_axis(const PadAxisBinding& b, double value) {
  if (!std::isfinite(value)) return 0.0;
  const double v = std::clamp(value, -1.0, 1.0);
  const double deadzone = std::isfinite(b.deadzone) ? std::clamp(b.deadzone, 0.0, 0.9) : 0.9;
  const double a = std::fabs(v);
  if (a <= deadzone) return 0.0;
  const double rescaled = std::min(1.0, (a - deadzone) / (1.0 - deadzone));
  const double e = std::isfinite(b.expo) ? std::clamp(b.expo, 0.0, 1.0) : 0.0;
  const double curved = (1.0 - e) * rescaled + e * rescaled * rescaled * rescaled;
  const double scale = std::isfinite(b.scale) ? std::clamp(b.scale, 0.0, 10.0) : 0.0;
  const double sign = (v < 0) != b.invert ? -1.0 : 1.0;
  return sign * curved * scale;
}

bool pad_input_down(const PadState& pad, const PadInput& input) {
  const auto i = static_cast<std::size_t>(std::max(0, input.index));
  switch (input.kind) {
    case PadInput::Kind::Button:
      return pad.mapped && i < pad.buttons.size() && pad.buttons[i];
    case PadInput::Kind::RawButton:
      return i < pad.raw_buttons.size() && pad.raw_buttons[i] != 0;
    case PadInput::Kind::Axis:
    case PadInput::Kind::RawAxis:
      break;
  }
  return false;
}

double pad_input_value(const PadState& pad, const PadInput& input) {
  const auto i = static_cast<std::size_t>(std::max(0, input.index));
  switch (input.kind) {
    case PadInput::Kind::Axis:
      return pad.mapped && i < pad.axes.size() ? pad.axes[i] : 0.0;
    case PadInput::Kind::RawAxis:
      return i < pad.raw_axes.size() ? pad.raw_axes[i] : 0.0;
    case PadInput::Kind::Button:
    case PadInput::Kind::RawButton:
      break;
  }
  return 0.0;
}

const PadButtonBinding* find_pad_button(const GamepadMapping& mapping, const PadInput& input,
                                        PadLayer layer) {
  for (const PadButtonBinding& b : mapping.buttons) {
    if (b.input == input && in_layer(b.layer, layer)) return &b;
  }
  return nullptr;
}

const PadAxisBinding* find_pad_axis(const GamepadMapping& mapping, const PadInput& input,
                                    PadLayer layer) {
  for (const PadAxisBinding& b : mapping.axes) {
    if (b.input == input && in_layer(b.layer, layer)) return &b;
  }
  return nullptr;
}

GamepadMapper::GamepadMapper(const GamepadMapping& mapping)
    : mapping_(mapping), rates_(mapping.axes.size()) {}

void GamepadMapper::observe_motion(MotionState state) {
  const bool running = state == MotionState::Running;
  // Motion that ran and ended (anyone's stop, a fault, a lapsed lease) is over for the pad too:
  // a renewal must never restart it.
  if (observed_ && loop_running_ && !running) motion_held_ = false;
  observed_ = true;
  loop_running_ = running;
}

bool GamepadMapper::was_down(const PadMemory& m, const PadInput& input) const {
  const auto i = static_cast<std::size_t>(std::max(0, input.index));
  switch (input.kind) {
    case PadInput::Kind::Button:
      return m.mapped && i < m.buttons.size() && m.buttons[i];
    case PadInput::Kind::RawButton:
      return i < m.raw_buttons.size() && m.raw_buttons[i] != 0;
    case PadInput::Kind::Axis:
    case PadInput::Kind::RawAxis:
      break;
  }
  return false;
}

bool GamepadMapper::pressed(const PadState& pad, const PadMemory& m, const PadInput& in) const {
  return pad_input_down(pad, in) && !was_down(m, in);
}

void GamepadMapper::warn(std::string text, double now_s) {
  warning_ = std::move(text);
  warning_until_s_ = now_s + kPadWarningS;
}

void GamepadMapper::release_motion(std::vector<Command>& out) {
  if (!motion_held_) return;
  Command c = simple(ActionId::MotionStart);
  c.held = true;
  c.released = true;  // the lease ends now: the loop ramps down at once
  out.push_back(c);
  motion_held_ = false;
}

void GamepadMapper::lose_active(double now_s, std::vector<Command>& out) {
  const bool moving = motion_held_;
  release_motion(out);
  warn(moving ? "pad disconnected: gait stopping" : "pad disconnected", now_s);
  active_ = -1;
  layer_ = PadLayer::Base;
  deadman_ = false;
  for (AxisRate& r : rates_) r = {};
}

void GamepadMapper::act_on_button(const PadButtonBinding& b, bool deadman, double now_s,
                                  std::vector<Command>& out) {
  Command c = b.command;
  switch (c.action) {
    case ActionId::MotionEstop:
      return;  // sent first, from any pad (update())
    case ActionId::MotionStart:
    case ActionId::MotionHome:
    // A sequence's gates that set it moving again (on, back, resume) are starts too.
    case ActionId::SequenceNext:
    case ActionId::SequenceBack:
    case ActionId::SequencePause:
      if (!deadman) {
        warn(std::string(action_info(c.action).name) + " ignored: hold the deadman", now_s);
        return;
      }
      if (c.action == ActionId::MotionStart) {
        c.held = true;  // the gait depends on the lease the deadman renews
        motion_held_ = true;
        last_renew_s_ = now_s;
      }
      break;
    case ActionId::MotionStop:
    case ActionId::MotionDisarm:
      motion_held_ = false;  // the pad's own stop stands: no renewal restarts the gait
      break;
    default:
      break;
  }
  out.push_back(c);
}

void GamepadMapper::drive_axes(const PadState& pad, PadLayer layer, bool deadman, double dt_s,
                               std::vector<Command>& out) {
  for (std::size_t i = 0; i < mapping_.axes.size(); ++i) {
    const PadAxisBinding& b = mapping_.axes[i];
    AxisRate& rate = rates_[i];
    double raw = pad_input_value(pad, b.input);
    if (!std::isfinite(raw)) {
      ++status_.nan_axis_values;
      raw = 0.0;
    }
    const double shaped = deadman && in_layer(b.layer, layer) ? shape_axis(b, raw) : 0.0;
    const int sign = shaped > 0 ? 1 : shaped < 0 ? -1 : 0;
    if (sign == 0) {
      rate = {};
      continue;
    }
    if (sign != rate.sign) {
      rate.sign = sign;
      rate.accumulated = 1.0;  // the first step at once, as a key press gives it
    } else {
      rate.accumulated += std::min(kAxisMaxStepsPerS, kAxisStepsPerS * std::fabs(shaped)) * dt_s;
    }
    const auto [plus, minus] = axis_actions(b.control);
    // At most a few steps per update, so a late poll never sends a burst.
    for (int n = 0; rate.accumulated >= 1.0 && n < 3; ++n) {
      out.push_back(simple(sign > 0 ? plus : minus));
      rate.accumulated -= 1.0;
    }
    rate.accumulated = std::min(rate.accumulated, 1.0);
  }
}

void GamepadMapper::update(std::span<const PadState> pads, double now_s,
                           std::vector<Command>& out) {
  double dt_s = 0.0;
  if (std::isfinite(now_s)) {
    if (have_time_) dt_s = std::clamp(now_s - last_now_s_, 0.0, 0.1);
    last_now_s_ = now_s;
    have_time_ = true;
  } else {
    now_s = last_now_s_;
  }

  const auto memory_of = [&](int id) {
    return std::find_if(memory_.begin(), memory_.end(),
                        [id](const PadMemory& m) { return m.instance_id == id; });
  };
  const auto state_of = [&](int id) {
    return std::find_if(pads.begin(), pads.end(),
                        [id](const PadState& p) { return p.instance_id == id; });
  };

  // Pads gone: forget them; the leading one's motion stops at once.
  for (auto it = memory_.begin(); it != memory_.end();) {
    if (state_of(it->instance_id) != pads.end()) {
      ++it;
      continue;
    }
    if (it->instance_id == active_) lose_active(now_s, out);
    it = memory_.erase(it);
  }
  // A pad seen for the first time: what is down now is its baseline, not a press.
  for (const PadState& p : pads) {
    if (memory_of(p.instance_id) != memory_.end()) continue;
    PadMemory m;
    m.instance_id = p.instance_id;
    m.buttons = p.buttons;
    m.raw_buttons = p.raw_buttons;
    m.mapped = p.mapped;
    memory_.push_back(std::move(m));
  }

  // The stop first, from any pad, whatever its layer and deadman.
  for (const PadState& p : pads) {
    const PadMemory& m = *memory_of(p.instance_id);
    for (const PadButtonBinding& b : mapping_.buttons) {
      if (b.command.action != ActionId::MotionEstop || !pressed(p, m, b.input)) continue;
      out.push_back(b.command);
      motion_held_ = false;  // latched: no renewal may follow it
      break;
    }
  }

  // Leadership: the first pad to press its deadman.
  if (active_ < 0 && mapping_.deadman) {
    for (const PadState& p : pads) {
      if (!pressed(p, *memory_of(p.instance_id), *mapping_.deadman)) continue;
      active_ = p.instance_id;
      deadman_ = false;  // its press is handled below
      break;
    }
  }

  if (active_ >= 0) {
    const PadState& p = *state_of(active_);
    const PadMemory& m = *memory_of(active_);
    // A deadman down at first sight does not count until pressed again: only a press arms it.
    const bool down = pad_input_down(p, *mapping_.deadman);
    deadman_ = down && (deadman_ || pressed(p, m, *mapping_.deadman));
    if (!deadman_) release_motion(out);  // let go: the release in this same update
    layer_ = mapping_.modifier && pad_input_down(p, *mapping_.modifier) ? PadLayer::Modifier
                                                                        : PadLayer::Base;
    const bool started_before = motion_held_;
    for (std::size_t i = 0; i < kPadButtons + p.raw_buttons.size(); ++i) {
      const PadInput in =
          i < kPadButtons ? PadInput{PadInput::Kind::Button, static_cast<int>(i)}
                          : PadInput{PadInput::Kind::RawButton, static_cast<int>(i - kPadButtons)};
      if (!pressed(p, m, in)) continue;
      if (const PadButtonBinding* b = find_pad_button(mapping_, in, layer_)) {
        act_on_button(*b, deadman_, now_s, out);
      }
    }
    // The renewal: only for motion started before this update (a start just sent has its own
    // first lease), and only while the loop runs, when the console tells.
    if (deadman_ && motion_held_ && started_before && (!observed_ || loop_running_) &&
        now_s - last_renew_s_ >= kDeadmanRenewS - 1e-9) {
      Command c = simple(ActionId::MotionStart);
      c.held = true;
      out.push_back(c);
      last_renew_s_ = now_s;
    }
    drive_axes(p, layer_, deadman_, dt_s, out);
  }

  // Remember this poll for the next one's edges.
  for (const PadState& p : pads) {
    PadMemory& m = *memory_of(p.instance_id);
    m.buttons = p.buttons;
    m.raw_buttons = p.raw_buttons;
    m.mapped = p.mapped;
  }
  publish(pads, now_s);
}

void GamepadMapper::publish(std::span<const PadState> pads, double now_s) {
  status_.pads.assign(pads.begin(), pads.end());
  status_.active_instance = active_;
  status_.layer = active_ >= 0 ? layer_ : PadLayer::Base;
  status_.deadman_held = active_ >= 0 && deadman_;
  status_.motion_held = motion_held_;
  status_.warning.clear();
  if (now_s < warning_until_s_) {
    status_.warning = warning_;
    return;
  }
  const auto active = std::find_if(pads.begin(), pads.end(),
                                   [this](const PadState& p) { return p.instance_id == active_; });
  if (active == pads.end()) return;
  if (active->power == PadPower::Empty) status_.warning = "pad battery empty";
  if (active->power == PadPower::Low) status_.warning = "pad battery low";
}

}  // namespace snake
