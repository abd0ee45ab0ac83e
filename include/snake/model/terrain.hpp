#pragma once

#include <string>

#include "snake/model/robot_model.hpp"

namespace snake {

/// The ground the dry run's body moves on (a terrain file, `--terrain`): how its friction
/// differs from the robot profile's reference floor. Flat ground only.
struct Terrain {
  std::string name;
  std::string description;
  std::string source_path;  ///< the file it was loaded from, for messages
  double friction_along = 0.5;
  double friction_across = 0.5;
};

/// The robot as it meets `terrain`: its friction replaced by the terrain's.
inline RobotModel on_terrain(RobotModel robot, const Terrain& terrain) {
  robot.friction_along = terrain.friction_along;
  robot.friction_across = terrain.friction_across;
  return robot;
}

}  // namespace snake
