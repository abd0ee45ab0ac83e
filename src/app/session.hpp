// What every run shares: the recorder set-up and the opening commands.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snake/control/control_loop.hpp"
#include "snake/control/recorder.hpp"

namespace snake::app {

/// Opens the recorder of a run (the CSV at `path` if given, and always the flight recorder) and
/// attaches it to `loop`. Null, with the reason printed, when it cannot.
std::unique_ptr<Recorder> attach_recorder(ControlLoop& loop, std::size_t modules,
                                          const std::optional<std::string>& path);

/// What a run does first: preselect the gait, say the robot is on its side, then the script.
std::vector<TimedCommand> opening_commands(const std::optional<std::string>& gait,
                                           Orientation orientation,
                                           const std::vector<TimedCommand>& script);

Command simple_command(ActionId id, std::string_view text = {});

}  // namespace snake::app
