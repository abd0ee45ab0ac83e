// What the checks of scripts and keymaps against a run share: gait parameters, servo ids.
#pragma once

// Private to the config module (script_loader.cpp defines these; file_check.cpp uses them too).

#include <optional>
#include <string>
#include <vector>

#include "snake/control/actions.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::config {

/// One tunable parameter of a gait, copied out of the spec (path and range).
struct ParamFact {
  std::string path;
  ParamRange range;
};

/// Every tunable parameter of `gait`, in gait_params() order.
std::vector<ParamFact> param_facts(const GaitSpec& gait);

/// " (did you mean 'x'?)" when `word` is a typo away from one of `candidates`, else "".
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);

/// What is wrong with the servo a servo.* command names, if anything: no ID at all (`need_id`:
/// a script has no selected servo), or an id that `robot` (when given) does not have.
std::optional<std::string> servo_problem(const Command& command, const RobotModel* robot,
                                         bool need_id);

}  // namespace snake::config
