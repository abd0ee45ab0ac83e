#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "snake/gait/expression.hpp"
#include "snake/gait/gait_spec.hpp"

namespace snake {

/// The seed paper's second family of gaits: a task solved by patching distinct motions together
/// (stairs, gaps, a camera scan), each phase either a series of whole-body keyframes or a
/// differentiable gait run for a while, with the operator deciding when a phase is done.
/// Pure data, loaded from gaits/*.toml files with `kind = "sequence"` (config/gait_loader).

/// How the joints travel between two keyframes.
enum class Interpolation {
  Linear,  ///< straight, constant speed per segment (a velocity jump at each keyframe)
  Smooth,  ///< cubic through the keyframes: no velocity jump at a keyframe (C1)
};

/// A named number of the file ("stair_height_mm"), that keyframe angles may use in expressions:
/// one file serves several step sizes. Live-tunable within its range; a change takes effect at
/// the next phase boundary (or at once while the sequence waits at a gate or has not started).
struct SequenceParam {
  std::string name;
  double value = 0.0;  ///< as in the file
  ParamRange range;
};

/// Where in the file something was written, for the pre-flight's messages.
struct SourceSpot {
  int line = 0;
  int column = 0;
};

/// One whole-body pose to reach: an angle per module (expressions of the parameters), the time
/// to reach it from the pose before, and how long to stay there once reached.
struct Keyframe {
  std::string name;                    ///< optional label ("reach up"), "" when none
  std::vector<Expression> angles_deg;  ///< one per module, 0 = head
  /// Seconds from the pose before to this one. The plan stretches a move the robot's joint
  /// speed cannot make in that time (and the pre-flight says so); it never shortens one. The
  /// first keyframe of a sequence is where it starts: the loop blends into it, its move_s is
  /// not used.
  double move_s = 1.0;
  double hold_s = 0.0;  ///< seconds held once reached
  /// Modules that rest on the ground in this pose (the statics check's base); empty: the ones
  /// the pose rests on under gravity (see kinematics/statics).
  std::vector<std::size_t> base_modules;
  SourceSpot where;
};

/// How a gait phase ends.
enum class GaitPhaseEnd {
  Time,      ///< after duration_s of gait time
  Cycles,    ///< after `cycles` periods of the gait (gait_cycle_s)
  Operator,  ///< when the operator says so (sequence.next): the paper's operator-driven parts
};

struct SequencePhase {
  std::string name;
  /// A keyframe phase: these, in order (at least one).
  std::vector<Keyframe> keyframes;
  Interpolation interpolation = Interpolation::Smooth;
  /// A gait phase: the library gait of this name (empty for a keyframe phase), resolved when the
  /// gait folder is loaded (`gait` holds a copy then), run as the phase says.
  std::string gait_name;
  std::optional<GaitSpec> gait;
  GaitPhaseEnd end = GaitPhaseEnd::Time;
  double duration_s = 0.0;  ///< GaitPhaseEnd::Time
  double cycles = 0.0;      ///< GaitPhaseEnd::Cycles
  /// A gate: once the phase is done the sequence holds its last pose and waits for the operator
  /// (sequence.next goes on, sequence.back steps back). Operator-ended gait phases always wait.
  bool wait = false;
  SourceSpot where;

  bool is_gait() const { return !gait_name.empty(); }
};

/// A named stretch of the body, modules first..last inclusive, that poses may address by name.
struct BodySegment {
  std::string name;
  std::size_t first = 0;
  std::size_t last = 0;
};

struct SequenceSpec {
  std::string name;
  std::string description;
  std::string source_path;
  /// Which folder of the lookup it came from ("shipped", "user", "here", "given"; "" when loaded
  /// on its own): the operator sees whose gait it is.
  std::string origin;
  double transition_s = 1.0;     ///< the loop's blend into the sequence when it starts
  bool loop = false;             ///< after the last phase start again at the first; else one-shot
  std::size_t module_count = 0;  ///< modules each keyframe has an angle for (the robot's)
  std::vector<SequenceParam> params;
  std::vector<BodySegment> segments;
  std::vector<SequencePhase> phases;

  /// The parameters' names in order: what keyframe expressions were parsed with.
  std::vector<std::string> param_names() const {
    std::vector<std::string> names;
    for (const SequenceParam& p : params) names.push_back(p.name);
    return names;
  }
};

}  // namespace snake
