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
  /// The lowest point's height (m): 0 for a pose at rest under gravity; below 0 where a pose goes
  /// beneath its declared base's plane (the lower floor of a step, or a base that is not the
  /// lowest part of the pose).
  double lowest_m = 0.0;
  /// How far (m) the declared base's points lie from their plane at worst: a base that does not
  /// lie flat (0 with no base given).
  double base_error_m = 0.0;

  bool stable(double min_margin_m = 0.0) const { return margin_m > min_margin_m; }
};

struct StaticsOptions {
  /// A module touches the ground when one of its link's ends is within this of the ground plane.
  double contact_tolerance_m = 0.005;
};

/// The statics of the pose `angles_deg` (one per module, degrees). `base_modules`: the modules
/// that rest on the ground (their link's points set the ground plane: a least-squares plane through
/// them, its up side the side the base modules' own up axes point to -- not the centre of mass's
/// side, as over a gap or a step's edge the body may hang below its base; the centre of mass's
/// side only for a base standing on edge); they count as contacts, with any other module within
/// the tolerance of that plane. A base whose points lie on one line (within the tolerance) fixes
/// no plane: the plane through that line holding the base's mean up is taken, so a centre of mass
/// beside the line reads as tipping (margin < 0). Only this plane is modelled: a step's other
/// level or a gap's far side is not support.
///
/// Empty: the pose rests under gravity on its lowest points, exactly (locomotion.md step 3
/// without the soft-max): from the body's mean up (backbone()'s z) it pivots about its lowest
/// point, then its lowest edge, always lowering the centre of mass, until it stands on a face of
/// its convex hull that holds the centre of mass (margin >= 0) or balances on a line or a point
/// right below it (margin 0: a straight or planar pose on its edge). So with no base the margin
/// says how well the pose stands where it comes to rest, never that it tips.
/// Module ends are points: the modules' own width, which widens a real base, is not counted.
PoseStatics pose_statics(const RobotModel& robot, std::span<const double> angles_deg,
                         std::span<const std::size_t> base_modules = {},
                         Orientation orientation = Orientation::Upright,
                         const StaticsOptions& options = {});

}  // namespace snake
