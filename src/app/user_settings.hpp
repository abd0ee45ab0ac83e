// The user's config.toml merged under the command line, and where each value came from.
#pragma once

#include <set>
#include <string>
#include <vector>

#include "options.hpp"
#include "snake/config/file_search.hpp"
#include "snake/config/user_config.hpp"

namespace snake::app {

/// One setting as --print-config shows it: its value as TOML, and where it came from.
struct SettingRow {
  std::string key;     ///< config.toml's key: robot, port, baud, keymap, rate_hz, recording_folder
  std::string value;   ///< as TOML: "\"snake16\"", "[\"/dev/ttyUSB0\"]", "100"; "" = unset
  std::string source;  ///< "command line", "FILE:LINE:COL", "default"
  std::string note;    ///< what else to know: the file it resolves to, why a value is not used
};

/// The command line's options with the user's configuration merged in below them: each of
/// robot, port, baud, keymap, rate_hz and recording_folder the command line did not give
/// (`given` holds the flags it did, "--robot") is taken from `config` when it has it. The port
/// is not taken when the run is a dry run by its own flags (--dry-run, --fast, --terrain,
/// --sim-no-locomotion) or never drives servos (--evaluate, --replay, --report, --fit, --check):
/// the row says so. `default_recording_folder` is used when neither gives one. Pure.
std::vector<SettingRow> merge_user_config(Options& o, const UserConfig& config,
                                          const std::set<std::string>& given,
                                          const std::string& default_recording_folder);

/// --print-config's text: the merged settings as a config.toml a user can start from, each
/// with its source as a comment, then the folders files are looked up in.
std::string config_report(const std::vector<SettingRow>& rows, const std::string& config_path,
                          const std::vector<SearchFolder>& folders);

/// A TOML basic string: quotes, backslashes and control characters escaped.
std::string toml_string(const std::string& text);

/// `~/runs` -> `HOME/runs`; anything else unchanged.
std::string expand_home(const std::string& path, const std::string& home);

/// Where `--record` without a file name writes: `folder/YYYYMMDD-HHMMSS-LABEL.csv` (local time
/// `now_local`, as the operator reads a clock), with -2, -3... when that file exists.
std::string auto_recording_path(const std::string& folder, const std::string& label,
                                const std::string& timestamp);

}  // namespace snake::app
