#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_spec.hpp"

namespace snake {

/// A gait file's text with new parameter values, or why it could not be made.
struct GaitRewrite {
  std::string text;
  /// One line per value that differs from the file, e.g. "lateral.amplitude_deg 30 -> 35".
  std::vector<std::string> changes;
  std::string error;  ///< empty when `text` is the rewritten file

  bool ok() const { return error.empty(); }
};

/// The text of a gait file with the given parameter values written in place: only the
/// characters of each changed value (at the position the TOML parser reports) and of the `name`
/// string are replaced, so comments, blank lines and key order stay byte for byte. A profile
/// scale the file leaves at its default gets a new line at the end of its table. When `note` is
/// not empty it becomes a comment line right after the name line (replacing an earlier
/// "# tuned from" line there). Values are written in the shortest form that reads back as the
/// same double; non-finite values are refused. The result is parsed again with the gait loader
/// and every parameter compared with the value asked for, so a text this returns always loads.
/// `source_name` names the file in messages. Pure: no file is read or written.
GaitRewrite rewrite_gait_text(std::string_view source_text, std::string_view source_name,
                              std::span<const std::string> param_paths,
                              std::span<const double> values, std::string_view new_name,
                              std::string_view note);

/// The shortest text that a TOML reader parses to exactly `value` (finite), written as a float
/// ("35.0", "0.1", "1e-07"), or as an integer when `as_integer` and the value is a whole number
/// that an integer holds exactly.
std::string toml_number_text(double value, bool as_integer = false);

/// What saving a tuned gait did: the console logs the message and the changes.
struct SaveGaitOutcome {
  enum class Status { Saved, Exists, Failed } status = Status::Failed;
  std::string path;     ///< the file written, or the one that already exists
  std::string message;  ///< one line for the log
  std::vector<std::string> changes;
};

/// The name a tuned copy of gait `name` gets: "NAME_tuned" (a gait name is an identifier), and
/// the same name again for a gait that is already a tuned copy.
std::string tuned_gait_name(std::string_view name);

/// Writes the gait `original` (loaded from original.source_path) with `values` for the
/// parameters `param_paths` to `<folder of source_path>/<base>-tuned.toml`, where the gait is
/// named tuned_gait_name(original.name). An existing file is never replaced unless `overwrite`
/// (then Status::Exists and nothing is written). The file is written to a temporary file in the
/// same folder, proved to load with the gait loader, and renamed into place, so the folder never
/// holds a half-written or unloadable gait; a name already used by another gait of the folder
/// (which would stop the folder from loading) is refused. Blocks on file I/O: not for the
/// control thread.
/// `into_folder`, when not empty, is the folder written to instead of the original's (an
/// installed console saves the user's tuned gaits in their own folder, never the shipped one).
SaveGaitOutcome save_tuned_gait(const GaitSpec& original, std::span<const std::string> param_paths,
                                std::span<const double> values, bool overwrite,
                                const std::string& into_folder = {});

/// Writes `spec` (a teach-in) as `<folder>/<spec.name>.toml`, the same way: atomically, proved
/// to load, never over an existing file unless `overwrite`, refused when another file of the
/// folder has that name. With `original_text` (the file it was taught from), or when saving over
/// an earlier file of that name, that file's comments are kept (sequence_file_text).
SaveGaitOutcome save_sequence_file(const SequenceSpec& spec, const std::string& folder,
                                   bool overwrite, std::string_view original_text = {});

}  // namespace snake
