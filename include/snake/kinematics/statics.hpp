#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "snake/kinematics/backbone.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// Whether a pose stands: the seed paper's "avoid tipping away from the staircase". Using the
/// robot profile's module mass and length, the centre of mass of the pose and the support polygon
/// of the modules that rest on the ground, in the ground's plane.
struct PoseStatics {
  /// The pose's points (backbone(): joints head to tail) with the ground at z = 0, gravity -z.
  std::vector<Point3> points;
  /// Per module (link n, between points n and n + 1): 1 where it touches the ground.
  std::vector<std::uint8_t> contact;
  /// The support polygon: the convex hull of the contacts in the ground plane, counter-clockwise
  /// (x, y; z = 0).
  std::vector<Point3> support;
  Point3 centre_of_mass;  ///< every module's mass at its link's middle
  /// Signed distance (m) from the centre of mass, projected on the ground, to the support
  /// polygon's nearest edge: positive inside. A polygon with fewer than 3 corners (the body on a
  /// line) gives the negative distance to that line or point: only a straight line of contacts
  /// with the centre of mass exactly above it balances, and not robustly.
  double margin_m = 0.0;

  bool stable(double min_margin_m = 0.0) const { return margin_m > min_margin_m; }
};

struct StaticsOptions {
  /// A module touches the ground when one of its link's ends is within this of the ground plane.
  double contact_tolerance_m = 0.005;
};

/// The statics of the pose `angles_deg` (one per module, degrees). `base_modules`: the modules
/// that rest on the ground (their link's points set the ground plane: a least-squares plane through
/// them, its up side the side of the centre of mass); empty: the pose rests under gravity on its
/// lowest points (the down direction that minimises the centre of mass's height above them).
PoseStatics pose_statics(const RobotModel& robot, std::span<const double> angles_deg,
                         std::span<const std::size_t> base_modules = {},
                         Orientation orientation = Orientation::Upright,
                         const StaticsOptions& options = {});

}  // namespace snake
