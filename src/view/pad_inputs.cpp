// A pad's inputs as the views list them: names, values, what each is bound to, power words,
// and the status bar's pieces about the pads.

#include "pad_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "view_text.hpp"

namespace snake::view {
namespace {

constexpr double kDefaultDeadzone = 0.1;  ///< what the mapper uses for an axis nothing binds

bool in_layer(PadLayer binding, PadLayer now) {
  return binding == PadLayer::Both || binding == now;
}

std::string short_number(double v) {
  std::string s = fixed(v, 2);
  if (s.size() > 3 && s.back() == '0') s.pop_back();
  return s;
}

const char* control_name(AxisControl c) {
  switch (c) {
    case AxisControl::Speed:
      return "speed";
    case AxisControl::Steer:
      return "steer";
    case AxisControl::Param:
      return "param";  // the one under the console's cursor
  }
  return "?";
}

Piece piece(Role role, std::vector<Piece::Form> forms) {
  Piece p;
  p.forms = std::move(forms);
  p.role = role;
  return p;
}

Piece dropped() {
  return piece(Role::Normal, {{"", ""}});
}

/// The pad that leads, or the first one connected (whose battery matters before it leads).
const PadState* shown_pad(const GamepadStatus& pad) {
  for (const PadState& p : pad.pads) {
    if (p.instance_id == pad.active_instance) return &p;
  }
  return pad.active_instance < 0 && !pad.pads.empty() ? &pad.pads.front() : nullptr;
}

}  // namespace

std::string pad_short_name(const PadState& pad, const std::vector<PadState>& pads) {
  std::string name = pad.name.empty() ? std::string("pad") : pad.name;
  constexpr std::string_view kSuffix = " Controller";
  if (name.size() > kSuffix.size() &&
      name.compare(name.size() - kSuffix.size(), kSuffix.size(), kSuffix) == 0) {
    name.resize(name.size() - kSuffix.size());
  }
  // Two pads of one make: the id tells them apart, as the tester lists them.
  for (const PadState& other : pads) {
    if (other.instance_id != pad.instance_id && other.name == pad.name) {
      return cat({name, " #", integer(static_cast<long long>(pad.instance_id))});
    }
  }
  return name;
}

std::string_view battery_word(PadPower power) {
  // Only a level is worth a word on the status bar: wired or unknown say nothing.
  if (power == PadPower::Unknown || power == PadPower::Wired || power == PadPower::Max) return {};
  return pad_power_name(power);
}

std::vector<Input> axes_of(const PadState& p) {
  std::vector<Input> out;
  if (p.mapped) {
    for (std::size_t i = 0; i < kPadAxes; ++i) {
      const auto axis = static_cast<PadAxis>(i);
      out.push_back({{PadInput::Kind::Axis, static_cast<int>(i)},
                     std::string(pad_axis_name(axis)),
                     p.axes[i],
                     false,
                     axis == PadAxis::TriggerLeft || axis == PadAxis::TriggerRight});
    }
  } else {
    for (std::size_t i = 0; i < p.raw_axes.size(); ++i) {
      out.push_back({{PadInput::Kind::RawAxis, static_cast<int>(i)},
                     cat({"axis ", integer(i)}),
                     p.raw_axes[i],
                     false,
                     false});
    }
  }
  return out;
}

std::vector<Input> buttons_of(const PadState& p) {
  std::vector<Input> out;
  if (p.mapped) {
    for (std::size_t i = 0; i < kPadButtons; ++i) {
      out.push_back({{PadInput::Kind::Button, static_cast<int>(i)},
                     std::string(pad_button_name(static_cast<PadButton>(i))),
                     0.0,
                     p.buttons[i],
                     false});
    }
  } else {
    for (std::size_t i = 0; i < p.raw_buttons.size(); ++i) {
      out.push_back({{PadInput::Kind::RawButton, static_cast<int>(i)},
                     cat({"button ", integer(i)}),
                     0.0,
                     p.raw_buttons[i] != 0,
                     false});
    }
  }
  return out;
}

/// Whether `in` is down on `p` (an axis past half its travel, as a trigger used as a button).
bool pressed(const PadState& p, const PadInput& in) {
  const auto i = static_cast<std::size_t>(std::max(0, in.index));
  switch (in.kind) {
    case PadInput::Kind::Button:
      return p.mapped && i < kPadButtons && p.buttons[i];
    case PadInput::Kind::RawButton:
      return i < p.raw_buttons.size() && p.raw_buttons[i] != 0;
    case PadInput::Kind::Axis:
      return p.mapped && i < kPadAxes && p.axes[i] > 0.5;
    case PadInput::Kind::RawAxis:
      return i < p.raw_axes.size() && p.raw_axes[i] > 0.5;
  }
  return false;
}

const PadButtonBinding* button_binding(const GamepadMapping& m, const PadInput& in,
                                       PadLayer layer) {
  for (const PadButtonBinding& b : m.buttons) {
    if (b.input == in && in_layer(b.layer, layer)) return &b;
  }
  return nullptr;
}

const PadAxisBinding* axis_binding(const GamepadMapping& m, const PadInput& in, PadLayer layer) {
  for (const PadAxisBinding& b : m.axes) {
    if (b.input == in && in_layer(b.layer, layer)) return &b;
  }
  return nullptr;
}

/// The deadzone drawn on an axis: its binding's in this layer, else any binding's of it.
double deadzone_of(const GamepadMapping& m, const PadInput& in, PadLayer layer) {
  if (const PadAxisBinding* b = axis_binding(m, in, layer)) return b->deadzone;
  for (const PadAxisBinding& b : m.axes) {
    if (b.input == in) return b.deadzone;
  }
  return kDefaultDeadzone;
}

std::string signed_value(double v) {
  const std::string s = fixed(v, 2);
  return s.front() == '-' ? s : cat({"+", s});
}

std::string axis_text(const PadAxisBinding& b) {
  std::string out = cat({control_name(b.control), " x", short_number(b.scale)});
  if (b.expo > 0.0) out += cat({" expo ", short_number(b.expo)});
  if (b.invert) out += " inverted";
  return out;
}

std::string power_text(PadPower power) {
  if (power == PadPower::Wired) return "wired";
  const std::string_view word = battery_word(power);
  return word.empty() ? std::string("power unknown") : cat({"battery ", word});
}

Role power_role(PadPower power) {
  if (power == PadPower::Empty) return Role::Fault;
  if (power == PadPower::Low) return Role::Warn;
  return Role::Normal;
}

void gamepad_pieces(std::vector<Piece>& pieces, const ConsoleInfo& info, const LoopSnapshot& s,
                    const GamepadStatus& pad) {
  const Glyphs& g = glyphs(info.ascii);
  if (!pad.warning.empty()) {
    pieces.push_back(piece(Role::Warn, {{"", pad.warning},
                                        {"", truncate(pad.warning, 40, g.ellipsis)},
                                        {"", truncate(pad.warning, 24, g.ellipsis)}}));
  } else {
    pieces.push_back(dropped());
  }
  const PadState* active = nullptr;
  for (const PadState& p : pad.pads) {
    if (p.instance_id == pad.active_instance && pad.active_instance >= 0) active = &p;
  }
  // Nothing to say while no pad is there to lead: the keyboard always does then.
  if (!pad.enabled || (pad.pads.empty() && active == nullptr)) {
    for (int k = 0; k < 4; ++k) pieces.push_back(dropped());
    return;
  }
  if (active != nullptr) {
    const std::string name = pad_short_name(*active, pad.pads);
    pieces.push_back(piece(Role::Highlight, {{"lead", truncate(name, 16, g.ellipsis)},
                                             {"lead", truncate(name, 10, g.ellipsis)},
                                             {"", truncate(name, 10, g.ellipsis)}}));
    const bool moving = s.state == MotionState::Running || s.state == MotionState::Stopping;
    const Role up = moving ? Role::Warn : Role::Normal;
    const std::string state = pad.deadman_held ? "held" : "up";
    pieces.push_back(piece(pad.deadman_held ? Role::Ok : up, {{"deadman", state}, {"dm", state}}));
  } else {
    pieces.push_back(piece(Role::Normal, {{"lead", "keyboard"}, {"lead", "keys"}, {"", "keys"}}));
    pieces.push_back(dropped());
  }
  if (pad.layer == PadLayer::Modifier) {
    pieces.push_back(piece(Role::Highlight, {{"", "layer 2"}, {"", "L2"}}));
  } else {
    pieces.push_back(dropped());
  }
  const PadState* p = shown_pad(pad);
  const std::string_view battery = p != nullptr ? battery_word(p->power) : "";
  if (battery.empty()) {
    pieces.push_back(dropped());
  } else {
    const Role role = p->power == PadPower::Empty ? Role::Fault
                      : p->power == PadPower::Low ? Role::Warn
                                                  : Role::Normal;
    pieces.push_back(
        piece(role, {{"battery", std::string(battery)}, {"bat", std::string(battery)}}));
  }
}

}  // namespace snake::view
