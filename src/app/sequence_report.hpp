// The pre-flight of a keyframe sequence on a robot, for --describe-gait and --check.
#pragma once

#include <string>
#include <vector>

#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

/// What a sequence asks of a robot, checked before it runs: the player's plan (joint limits, joint
/// speeds: stretched moves, angles that are not finite, gait phases whose gait fails its own
/// pre-flight) and the statics of every keyframe that declares the modules it rests on (its centre
/// of mass must stay over their support polygon), each at the file's parameter values and at
/// every parameter's min and max (the others at their values): one file serves that whole range.
struct SequenceCheck {
  std::vector<std::string> errors;  ///< the sequence should not run as it is
  std::vector<std::string> notes;   ///< worth knowing: slowed moves, keyframes left unchecked
  bool ok() const { return errors.empty(); }
};

SequenceCheck check_sequence(const SequenceSpec& spec, const RobotModel& robot);

}  // namespace snake::app
