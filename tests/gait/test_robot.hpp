#pragma once

#include "snake/gait/gait_spec.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::testing {

/// A robot like the paper's: `modules` modules, even ones vertical, limits +-90 deg.
inline RobotModel test_robot(std::size_t modules = 16, double max_speed_deg_s = 240.0) {
  RobotModel robot;
  robot.name = "test";
  for (std::size_t n = 0; n < modules; ++n) {
    robot.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  robot.max_joint_speed_deg_s = max_speed_deg_s;
  return robot;
}

/// A gait with one sine on each axis.
inline GaitSpec two_axis_gait(SineComponent vertical, SineComponent lateral,
                              double vertical_offset = 0.0, double lateral_offset = 0.0) {
  GaitSpec gait;
  gait.name = "test";
  gait.axis(Axis::Vertical).base = vertical;
  gait.axis(Axis::Vertical).offset_deg = vertical_offset;
  gait.axis(Axis::Lateral).base = lateral;
  gait.axis(Axis::Lateral).offset_deg = lateral_offset;
  return gait;
}

/// The phase of `gait` at gait time `time_s`, as if it had run at its present frequencies.
inline WavePhase phase_at(const GaitSpec& gait, double time_s) {
  WavePhase phase;
  phase.reset(gait, time_s);
  return phase;
}

}  // namespace snake::testing
