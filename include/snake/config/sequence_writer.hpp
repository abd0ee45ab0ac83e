#pragma once

#include <string>
#include <string_view>

#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_spec.hpp"

namespace snake {

/// A whole sequence file (`kind = "sequence"`) for `spec`, that load_sequence_text (with
/// spec.module_count modules) loads back equal: every field, each keyframe's angles written in
/// full (the pose so far, so keyframes need no earlier ones to be read), expressions kept as
/// written, numbers in the shortest form that reads back as the same double. The file's
/// `interpolation` is the one of its first gait phase (gait phases have no setting of their
/// own), else of its first phase; keyframe phases that differ say so. Gait phases are written by
/// `gait_name` (SequencePhase::gait is resolved again when the folder loads). Pure.
/// Throws std::invalid_argument for what the format cannot hold: a non-finite number, a base
/// that is not one run of modules first..last, a keyframe without module_count angles.
std::string sequence_file_text(const SequenceSpec& spec);

/// As above, keeping an operator's notes from `original_text` (the file `spec` was loaded from
/// and edited, by teach-in say): its leading comment block, and the comment lines directly above
/// each [[phase]], [[phase.keyframe]], [params.NAME] and [segments] header whose table still
/// exists, matched by name (a phase by its name, a keyframe by its phase's and its own: unnamed
/// keyframes keep none; phases of one name in order). Comments elsewhere (after a value, or
/// above plain keys) are not kept. When `original_text` is not TOML only its leading comment
/// block is kept.
std::string sequence_file_text(const SequenceSpec& spec, std::string_view original_text);

/// A whole differentiable-gait file for `gait` (schema 1: both axes with their profile scales
/// and extra components, segments with their overrides and negations, the corner bend, the
/// tuning ranges) that load_gait_text loads back equal (the tuning ranges in the loader's order).
/// What `--fit` writes. Throws std::invalid_argument for a non-finite number.
std::string gait_file_text(const GaitSpec& gait);

}  // namespace snake
