// --fit: a differentiable gait fitted to a keyframe sequence (the paper's re-targeting idea).
#pragma once

#include "options.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

/// Loads the sequence `options.fit`, samples what the player would play, fits sums of sines per
/// axis (kinematics/sine_fit), writes the gait to `options.out` (never over an existing file;
/// the text is loaded back before it is written) and prints the fit error per module and the K
/// used. Returns the exit status: 0 written, 1 the file could not be written, 2 bad input.
int run_fit(const Options& options, const RobotModel& robot, const GaitLibrary& library);

}  // namespace snake::app
