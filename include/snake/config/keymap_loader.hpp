#pragma once

#include <string>
#include <string_view>

#include "snake/config/loaded.hpp"
#include "snake/input/keymap.hpp"

namespace snake {

/// Loads a keymap file (keymaps/*.toml) strictly: `schema = 1`, `name`, an optional
/// `description`, then `[[bind]]` tables, each with `key` (a chord, see normalise_chord),
/// `action` (a name from the action table), optional `args` (strings and numbers, as in scripts)
/// and optional `mode`: "toggle" (the default: acts once per press) or "hold" (acts while the key
/// auto-repeats; sets command.held). Only held bindings renew the operator-input lease, so hold
/// is meant for motion.start, steer.* and gait.* adjustments; it is accepted on any action.
///
/// Every problem is reported, each at its value: unknown keys, a chord that is no key, an
/// unknown action, arguments that do not fit it, a chord bound twice (case and terminal aliases
/// such as ctrl+i for tab included), a bad mode, and a keymap without a key for motion.estop or
/// for app.quit.
///
/// An optional `[gamepad]` part (Keymap::gamepad; SDL game-controller names, see gamepad.hpp):
/// - `deadman` (required): a button's name or a raw button index; `modifier` (optional) likewise,
///   a different button. Neither may also be bound to an action.
/// - `[[gamepad.button]]`: `button` (a name) or `raw_button` (0..127), exactly one; `action`,
///   `args` as for keys; `layer` "base" (the default), "modifier" (needs a modifier) or "both".
///   motion.estop is always put in both layers, whatever `layer` says, so a held modifier never
///   hides the stop. An input bound twice in overlapping layers is an error at the second.
/// - `[[gamepad.axis]]`: `axis` (a name; the triggers also as triggerleft/triggerright) or
///   `raw_axis` (0..63); `control` "speed" | "steer" | "param" (required); `deadzone` [0, 0.9]
///   (0.1), `scale` (0, 10] (1), `expo` [0, 1] (0), `invert` (false), `layer` as for buttons.
/// Every number is checked finite and in range; unknown keys and names are errors with a
/// suggestion (a pad's own label such as "L1" or "circle" suggests SDL's name).
Loaded<Keymap> load_keymap_file(const std::string& path);
Loaded<Keymap> load_keymap_text(std::string_view text, const std::string& path);

}  // namespace snake
