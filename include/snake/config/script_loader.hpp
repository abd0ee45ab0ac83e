#pragma once

#include <string>
#include <string_view>
#include <vector>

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

}  // namespace snake
