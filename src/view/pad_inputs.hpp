// A pad's inputs as the views list them: names, values, bindings, power words.
#pragma once

// Private to the view: the input tester lists a pad's inputs through these and the status bar
// names a pad and its battery with them.

#include <string>
#include <string_view>
#include <vector>

#include "snake/input/gamepad.hpp"
#include "snake/view/console_view.hpp"
#include "snake/view/text_canvas.hpp"
#include "view_text.hpp"

namespace snake::view {

/// One input of a pad as the tester lists it.
struct Input {
  PadInput input;
  std::string name;
  double value = 0.0;    ///< axes: -1..1 (triggers 0..1)
  bool pressed = false;  ///< buttons
  bool trigger = false;  ///< an axis whose rest is at one end
};

/// A mapped pad's inputs by SDL name; a pad SDL has no mapping for by raw index ("axis 3").
std::vector<Input> axes_of(const PadState& p);
std::vector<Input> buttons_of(const PadState& p);
/// Whether `in` is down on `p` (an axis past half its travel, as a trigger used as a button).
bool pressed(const PadState& p, const PadInput& in);

/// The binding of `in` in `layer` (a Both binding is in each), or none.
const PadButtonBinding* button_binding(const GamepadMapping& m, const PadInput& in, PadLayer layer);
const PadAxisBinding* axis_binding(const GamepadMapping& m, const PadInput& in, PadLayer layer);
/// The deadzone drawn on an axis: its binding's in this layer, else any binding's of it, else
/// 0.1 (the mapper's default).
double deadzone_of(const GamepadMapping& m, const PadInput& in, PadLayer layer);

/// "+0.42", "-1.00": signed, so that a column of values lines up.
std::string signed_value(double v);
/// "steer x2.5 expo 0.3 inverted": what an axis drives and how it is shaped.
std::string axis_text(const PadAxisBinding& b);
/// "battery low", "wired", "power unknown", and its role (empty: Fault, low: Warn).
std::string power_text(PadPower power);
Role power_role(PadPower power);

/// A pad's name for the status bar: without a trailing " Controller" ("Xbox Wireless"), with
/// "#id" when another connected pad has the same name.
std::string pad_short_name(const PadState& pad, const std::vector<PadState>& pads);
/// "empty", "low", "medium", "full" for a battery; "" where SDL does not say or the pad is wired.
std::string_view battery_word(PadPower power);

/// The status bar's pieces about the gamepads, appended to `pieces`: the warning first (it is
/// why the operator looks), then which input leads, the deadman while a pad leads, the layer
/// while the modifier is held, and the battery where SDL reports one. Always five pieces, those
/// with nothing to say empty (none but the warning without a pad, or with gamepads off).
void gamepad_pieces(std::vector<Piece>& pieces, const ConsoleInfo& info, const LoopSnapshot& s,
                    const GamepadStatus& pad);

}  // namespace snake::view
