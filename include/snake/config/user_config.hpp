#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "snake/config/loaded.hpp"

namespace snake {

/// A value of the user's configuration with the line:col it was written at, so that
/// --print-config can say where each value came from.
template <class T>
struct ConfigValue {
  T value;
  int line = 0;
  int column = 0;
};

/// $XDG_CONFIG_HOME/snake-console/config.toml: the defaults of one machine (the robot laptop's
/// robot, port and keymap). Every key is optional; the command line overrides each.
struct UserConfig {
  std::string path;                               ///< the file read ("" when there was none)
  std::optional<ConfigValue<std::string>> robot;  ///< a profile's name or path (--robot)
  std::optional<ConfigValue<std::vector<std::string>>> ports;  ///< one per bus (--port)
  std::optional<ConfigValue<int>> baud;                        ///< --baud
  std::optional<ConfigValue<std::string>> keymap;  ///< a keymap's name or path (--keymap)
  std::optional<ConfigValue<double>> rate_hz;      ///< --rate
  /// Where `--record` without a file name writes (a leading "~/" is the home folder).
  std::optional<ConfigValue<std::string>> recording_folder;
};

/// Reads a user configuration strictly: unknown keys (with a suggestion), wrong types, a baud
/// the servos do not support, a rate outside 1..1000 Hz or not finite, an empty port are
/// errors at `path:line:col`.
Loaded<UserConfig> load_user_config_text(std::string_view text, const std::string& path);
/// The file at `path`; a file that is not there is an empty configuration, not an error.
Loaded<UserConfig> load_user_config_file(const std::string& path);

}  // namespace snake
