#pragma once

#include <optional>
#include <string>

#include "snake/bus/servo_bus.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

struct HeadlessRunConfig {
  double duration_s = 10.0;
  double rate_hz = 100.0;
  bool fast = false;  ///< skip the real-time sleeps (dry run only)
  Orientation orientation = Orientation::Upright;
  std::optional<std::string> record;  ///< CSV path
  /// When set, a line of joint angles is printed this often (the demo).
  std::optional<double> print_every_s;
};

/// Runs a gait with no terminal UI: opens the bus and checks the servos, arms (goal = present),
/// then one tick per control period for duration_s of gait time: read feedback, sample the gait,
/// limit, write goals, record. Ends holding the last pose with torque off. Returns the exit status.
int run_headless(const RobotModel& robot, const GaitSpec& gait, ServoBus& bus,
                 const HeadlessRunConfig& config);

}  // namespace snake::app
