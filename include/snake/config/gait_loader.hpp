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
/// (`path:line:col`, expression errors at their character). Keyframes must give an angle for each
/// of the robot's `module_count` modules (directly or through segments). Gait phases name a gait
/// of the library: they are resolved (SequencePhase::gait) by load_gait_dir, or by
/// resolve_sequence_gaits() for a file loaded on its own.
Loaded<SequenceSpec> load_sequence_file(const std::string& path, std::size_t module_count);
Loaded<SequenceSpec> load_sequence_text(std::string_view text, const std::string& path,
                                        std::size_t module_count);

/// The gaits and sequences of a directory, each sorted by name (names are unique across both).
struct GaitLibrary {
  std::vector<GaitSpec> gaits;
  std::vector<SequenceSpec> sequences;

  const GaitSpec* find(std::string_view name) const;
  const SequenceSpec* find_sequence(std::string_view name) const;
  std::vector<std::string> names() const;  ///< the gaits', then the sequences'
};

/// Fills in the gaits `spec`'s gait phases name, from `gaits`; a name that is not there is a
/// diagnostic at the phase's `gait` key (with a did-you-mean).
Diagnostics resolve_sequence_gaits(SequenceSpec& spec, const std::vector<GaitSpec>& gaits);

/// Loads every *.toml in `dir` (gaits, and sequences with keyframes for `module_count` modules);
/// a bad file or two files with the same name are errors.
Loaded<GaitLibrary> load_gait_dir(const std::string& dir, std::size_t module_count = 16);

}  // namespace snake
