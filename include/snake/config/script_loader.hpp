#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/config/loaded.hpp"
#include "snake/control/actions.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// A timed list of operator actions for repeatable runs (select, arm, start, change a parameter
/// at 4 s, stop at 10 s).
struct Script {
  struct Step {
    double at_s = 0.0;  ///< seconds from the start of the run
    Command command;
    /// Line of the step's arguments in the file (of its action when it has none), where checks
    /// made when the run starts (gait names, parameter paths) point.
    int line = 0;
    int column = 0;  ///< and its column
  };

  std::string description;
  std::vector<Step> steps;  ///< in file order, which is time order

  /// The time of the last step (0 when there is none).
  double end_s() const;
};

/// Loads a script file strictly: `schema = 1`, an optional `description` and `[[step]]` tables
/// with `at_s` (seconds, never decreasing), `action` and optional `args` (strings or numbers).
/// Every problem is reported, each at its value; an action only the console can do
/// (console_only_action) is one. Gait names, parameter paths and servo ids are not checked here:
/// the loader does not know the gait library or the robot (check_script_against does).
Loaded<Script> load_script_file(const std::string& path);
Loaded<Script> load_script_text(std::string_view text, const std::string& path);

/// The run a script or keymap would drive, for the checks its loader cannot make alone.
struct RunTarget {
  const GaitLibrary* gaits = nullptr;  ///< the gait folder (--gaits); null: gaits not checked
  const RobotModel* robot = nullptr;   ///< the robot (--robot); null: servo ids not checked
  /// The gait selected when a script starts (--gait); empty: the control loop's default,
  /// 'sidewinding' when the library has it, else its first gait.
  std::string first_gait;
};

/// What the loader cannot check alone, against the run `target` describes (`path` is the
/// script's, for the messages). It follows the gait in effect step by step, from the first gait
/// through every gait.select, gait.next and gait.prev in order (next and prev in the library's
/// name order, wrapping around, as the control loop does): every gait.select names a gait of the
/// library; every gait.set, gait.increase and gait.decrease names a parameter of the gait in
/// effect at that step, and every gait.set value lies within that gait's range (the run would
/// clamp it). Every servo.* action names its servo (a script has no selected servo), and with a
/// robot the id is one of its servos. Each problem at its step's arguments, with a suggestion
/// when a name is a typo away from a real one; after an unknown gait.select the parameters are
/// not checked until a known gait is selected (that step already has its message).
/// `more_sources`: the names of the motion sources the run has beyond the gait folder's, after
/// its sequences (a recording played on the robot, --play-recording); they have no parameters.
Diagnostics check_script_against(const Script& script, const RunTarget& target,
                                 const std::string& path,
                                 const std::vector<std::string>& more_sources = {});

/// Whether only the console can carry out the action named `action`: the ui.* actions (they
/// change the screen, not the robot) and gait.save (it writes a file and asks for a second
/// press). A script that names one is refused where it names it.
bool console_only_action(std::string_view action);

}  // namespace snake
