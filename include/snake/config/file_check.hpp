#pragma once

#include <cstddef>
#include <string>

#include "snake/config/gait_loader.hpp"
#include "snake/config/script_loader.hpp"
#include "snake/core/diagnostic.hpp"

namespace snake {

/// The largest file any loader or --check reads: 1 MiB, far beyond any robot profile, gait,
/// script, keymap or terrain. Only regular files are read at all (never a device, a FIFO or a
/// folder).
inline constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;

enum class FileKind { Robot, Gait, Sequence, Script, Keymap, Terrain, UserConfig, Unknown };

const char* file_kind_name(FileKind kind);

struct FileCheck {
  FileKind kind = FileKind::Unknown;
  Diagnostics diagnostics;
};

/// Validates any of the console's files, telling its kind from its content (a sequence has a
/// `kind` key, a terrain `kind = "terrain"` (or a typo of it), a robot profile [[module]]
/// tables, a gait [vertical]/[lateral] tables, a script [[step]] tables, a keymap [[bind]]
/// tables). A sequence is loaded for the robot `target` gives
/// (its module count and even_module_axis; without one, the shipped 16 modules with even modules
/// vertical) and its gait phases are resolved against `target`'s gait folder when there is one
/// (check_sequence_against). A script is also checked against the run `target` describes
/// (check_script_against: gait names, the parameter paths and ranges of the gait in effect at
/// each step, servo ids); a keymap's bindings too (gait.select names a gait or sequence,
/// parameter paths some gait or sequence has, gait.set values within the widest range one gives
/// them, servo ids). What `target`
/// leaves null is not checked.
FileCheck check_file(const std::string& path, const RunTarget& target = {});

/// What a loaded sequence's file cannot say alone, against the run `target` describes (`path`
/// is the sequence's, for the messages): its gait phases name gaits of `target.gaits` (when
/// given). The seam for the sequence pre-flight (joint limits and speeds, statics: see
/// gait/sequence_player.hpp) on `target.robot`: its findings belong here, as diagnostics at the
/// keyframe (Keyframe::where) or gait phase (SequencePhase::where) they concern.
Diagnostics check_sequence_against(const SequenceSpec& spec, const RunTarget& target,
                                   const std::string& path);

}  // namespace snake
