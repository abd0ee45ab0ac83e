#pragma once

namespace snake {

/// A point in metres. In the body frame of backbone(): x toward the head, y to the robot's left,
/// z up. In the dry run's world (WorldSample): x and y on the ground, z up, the ground at z = 0.
struct Point3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

}  // namespace snake
