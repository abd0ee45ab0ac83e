// The run's settings settled before anything loads: config.toml under the command line, the
// files located, and the commands that only report them (--print-config, --list-keymaps...).
#pragma once

#include <optional>
#include <set>
#include <string>

#include "file_lookup.hpp"
#include "options.hpp"

namespace snake::app {

/// Reads the user's config.toml (or --config FILE; none with --no-config), merges it under the
/// command line, and replaces --robot and --keymap with the files they name. Runs
/// --print-config, --list-keymaps and --list-robots. Returns the exit status when the run ends
/// here (a command done, or a bad config.toml: its diagnostics printed, 2), else -1.
int settle_options(Options& o, const std::set<std::string>& given, const FileLookup& lookup);

/// A new file for a bare --record in `folder` (created with its parents), named after the time
/// and `label` (the gait); nothing, with the reason printed, when the folder cannot be made.
std::optional<std::string> new_recording_path(const std::string& folder, const std::string& label);

}  // namespace snake::app
