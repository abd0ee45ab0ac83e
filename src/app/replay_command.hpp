// --replay: the console driven by a recording.
#pragma once

#include <atomic>

#include "options.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

/// Loads the recording, checks it against the robot, and runs the replay console until the
/// operator quits. Exit status: 0, or 2 for a recording that does not load or fit the robot.
int run_replay(const Options& options, const RobotModel& robot, const GaitLibrary& library,
               const std::atomic<bool>& keep_going);

}  // namespace snake::app
