#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snake/control/control_loop.hpp"
#include "snake/control/recorder.hpp"

namespace snake::app {

/// The recorder of a run: the CSV at `path` if given, and always the flight recorder.
std::unique_ptr<Recorder> open_recorder(const ControlLoop& loop, std::size_t modules,
                                        const std::optional<std::string>& path, std::string& error);

/// What a run does first: preselect the gait, say the robot is on its side, then the script.
std::vector<TimedCommand> opening_commands(const std::optional<std::string>& gait,
                                           Orientation orientation,
                                           const std::vector<TimedCommand>& script);

Command simple_command(ActionId id, std::string_view text = {});

}  // namespace snake::app
