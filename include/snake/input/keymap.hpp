#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/control/actions.hpp"
#include "snake/input/gamepad.hpp"

namespace snake {

/// Momentary bindings act while the key is held: a terminal sends no key release, so each
/// auto-repeat renews the operator-input lease and motion stops when the repeats stop. Toggle
/// bindings act once per press (and a toggled start does not depend on the lease).
enum class BindingMode { Toggle, Hold };

struct Binding {
  std::string chord;  ///< normalised: "a", "A", "space", "ctrl+x", "up", "f1", "+"
  Command command;    ///< the action with its arguments; command.held set for Hold bindings
  BindingMode mode = BindingMode::Toggle;
  std::string action_text;  ///< as written: "gait.set lateral.amplitude_deg 35"
  int line = 0;             ///< where the binding is in its file
};

/// Key chords -> actions, loaded from keymaps/*.toml.
struct Keymap {
  std::string name;
  std::string description;
  std::string source_path;
  std::vector<Binding> bindings;  ///< file order
  GamepadMapping gamepad;         ///< the file's [gamepad] part (present = false without one)

  const Binding* find(std::string_view chord) const;
  /// The first chord bound to `action`, for the footer and messages ("" when unbound).
  std::string chord_for(ActionId action) const;
};

/// The canonical name of a chord, or nothing when it is not one: single printable ASCII
/// characters ("a", "A", "?", "+"), named keys (space, enter, tab, esc, backspace, delete,
/// insert, home, end, pgup, pgdn, up, down, left, right, f1..f12) and ctrl+ a letter. Names are
/// case-insensitive except single characters ("Space" -> "space", "CTRL+X" -> "ctrl+x").
std::optional<std::string> normalise_chord(std::string_view chord);

}  // namespace snake
