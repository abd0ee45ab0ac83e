#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "snake/config/loaded.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// Loads one gait file (gaits/*.toml) strictly, with every problem located.
Loaded<GaitSpec> load_gait_file(const std::string& path);
Loaded<GaitSpec> load_gait_text(std::string_view text, const std::string& path);

/// Loads one sequence file (`kind = "sequence"`, gaits/*.toml) strictly, every problem located
/// (`path:line:col`, expression errors at their character). Keyframes give an angle for each of
/// the robot's `module_count` modules (directly or through segments); `even_module_axis` is the
/// robot's (RobotModel::even_module_axis): which modules a pose's `vertical` and `lateral` mean.
/// Every expression is checked to be finite at the file's parameter values. Gait phases name a
/// gait of the library: they are resolved (SequencePhase::gait) by load_gait_dir, or by
/// resolve_sequence_gaits() for a file loaded on its own. A gait phase's `where` is the position
/// of its `gait` value, a keyframe phase's that of its [[phase]] header.
Loaded<SequenceSpec> load_sequence_file(const std::string& path, std::size_t module_count,
                                        Axis even_module_axis = Axis::Vertical);
Loaded<SequenceSpec> load_sequence_text(std::string_view text, const std::string& path,
                                        std::size_t module_count,
                                        Axis even_module_axis = Axis::Vertical);

/// One folder of a layered gait library (load_gait_folders).
struct GaitFolder {
  std::string path;
  std::string origin;     ///< origin_word() of where it was found: each spec's `origin`
  bool required = false;  ///< missing or empty is an error (--gaits DIR); else it is skipped
};

/// The gaits and sequences of a directory, each sorted by name (names are unique across both).
struct GaitLibrary {
  std::vector<GaitSpec> gaits;
  std::vector<SequenceSpec> sequences;
  /// Sequences of the folder written for another number of modules (every keyframe's `angles`
  /// one length, not the robot's): not loaded, one line each for the operator. The shipped
  /// stairs are keyframes of the 16-module robot; a 32-module profile still runs every gait.
  std::vector<std::string> skipped;
  /// The folders read, lowest precedence first.
  std::vector<GaitFolder> folders;
  /// One line per gait or sequence hidden by one of the same name from a later folder:
  /// "user sidewinding (PATH) hides shipped PATH".
  std::vector<std::string> overridden;

  const GaitSpec* find(std::string_view name) const;
  const SequenceSpec* find_sequence(std::string_view name) const;
  std::vector<std::string> names() const;  ///< the gaits', then the sequences'
};

/// Fills in the gaits `spec`'s gait phases name, from `gaits` (a copy each, in
/// SequencePhase::gait); a name that is not there is a diagnostic at the phase's `gait` value
/// (with a did-you-mean), and its phase is left unresolved.
Diagnostics resolve_sequence_gaits(SequenceSpec& spec, const std::vector<GaitSpec>& gaits);

/// Loads every *.toml in `dir`: a file with a `kind` key is a sequence (keyframes for
/// `module_count` modules, `vertical`/`lateral` as `even_module_axis` says), any other a gait.
/// Each sequence's gait phases are resolved against the folder's gaits. A bad file, a gait
/// phase naming no gait of the folder, or two files of one name (gait or sequence) are errors.
Loaded<GaitLibrary> load_gait_dir(const std::string& dir, std::size_t module_count = 16,
                                  Axis even_module_axis = Axis::Vertical);

/// The gaits of several folders in one library, `folders` lowest precedence first: a gait or
/// sequence of a later folder replaces any of the same name from an earlier one (the user's own
/// sidewinding hides the shipped one; GaitLibrary::overridden says so). Within a folder the
/// rules of load_gait_dir hold. A folder that is not there is skipped unless `required`; no
/// gait file in any folder is an error. Sequences resolve against the merged gaits.
Loaded<GaitLibrary> load_gait_folders(const std::vector<GaitFolder>& folders,
                                      std::size_t module_count = 16,
                                      Axis even_module_axis = Axis::Vertical);

}  // namespace snake
