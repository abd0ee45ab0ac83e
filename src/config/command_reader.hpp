// Reads an action and its arguments from a TOML table (scripts and keymaps share it).
#pragma once

// Private to the config module: the `action` and `args` keys that scripts and keymaps share.

#include <optional>
#include <string>

#include "snake/control/actions.hpp"
#include "toml_reader.hpp"

namespace snake::config {

/// An operator action as a file wrote it.
struct CommandRead {
  Command command;
  std::string
      text;        ///< the action and its arguments as written: "gait.set lateral.amplitude_deg 35"
  int line = 0;    ///< line of the arguments in the file (of the action when it has none)
  int column = 0;  ///< their column
};

/// Reads the required `action` and optional `args` (strings and numbers; numbers as the shortest
/// text that reads back as the same value) of `r`'s table into a command. Problems become
/// diagnostics: an unknown action at the action, arguments that do not fit at the arguments.
/// The caller still calls r.finish().
std::optional<CommandRead> read_command(TableReader& r);

}  // namespace snake::config
