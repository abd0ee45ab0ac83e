// Private to src/sim: the dry run's body on the ground inside SimBus (sim_world.cpp).
#pragma once

#include <limits>
#include <utility>
#include <vector>

#include "snake/kinematics/locomotion.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake {

struct SimBus::World {
  World(const RobotModel& robot, const LocomotionOptions& options, std::vector<double> angles)
      : model(robot, options, angles), joint_deg(std::move(angles)) {}

  LocomotionModel model;
  std::vector<double> joint_deg;  // scratch: the servos' measured joint angles
  double nm_per_ma = 0.0;         // the servo's torque constant
  double last_s = std::numeric_limits<double>::quiet_NaN();  // NaN: not stepped yet
};

}  // namespace snake
