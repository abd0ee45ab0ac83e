#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/config/loaded.hpp"
#include "snake/control/actions.hpp"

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
/// Every problem is reported, each at its value. Gait names and parameter paths are not checked
/// here: the loader does not know the gait library.
Loaded<Script> load_script_file(const std::string& path);
Loaded<Script> load_script_text(std::string_view text, const std::string& path);

/// What the loader cannot check alone, against the gait library of a run (`path` is the
/// script's, for the messages): every gait.select names one of its gaits, every gait.set,
/// gait.increase and gait.decrease names a parameter that some gait has, and every gait.set value
/// lies within the widest range a gait gives that parameter (the run then clamps it to the range
/// of the gait selected at that time). Each problem at its step's arguments, with a suggestion
/// when a name is a typo away from a real one.
Diagnostics check_script_against(const Script& script, const GaitLibrary& gaits,
                                 const std::string& path);

}  // namespace snake
