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
Loaded<Keymap> load_keymap_file(const std::string& path);
Loaded<Keymap> load_keymap_text(std::string_view text, const std::string& path);

}  // namespace snake
