// Private to src/kinematics: the chain's forward kinematics and the body frame, shared by the
// backbone (the shape view) and the statics (which also needs each link's own up axis).
#pragma once

#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "snake/model/robot_model.hpp"

namespace snake::kinematics_detail {

/// The chain in the head module's frame: module_count() + 1 joint points, head end first, and
/// each link's frame (its columns the link's forward, left and up axes).
struct Chain {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Matrix3d> frames;
};

/// See backbone(): locomotion.md's chain, started at the head end.
Chain chain(const RobotModel& robot, std::span<const double> angles_deg, Orientation orientation);

/// backbone()'s frame: the points' centroid and the body's mean direction (x, toward the head),
/// its mean up (z) and y = z cross x, all in the chain's frame.
struct BodyFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d x = Eigen::Vector3d::UnitX();
  Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
};
BodyFrame body_frame(const Chain& chain, double module_length_m);

}  // namespace snake::kinematics_detail
