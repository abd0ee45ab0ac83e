#pragma once

#include <span>
#include <vector>

#include "snake/core/point3.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// The backbone of the robot for the given joint angles (degrees, module 0 = head): the joint
/// positions from the head to the tail, module_length_m apart, found by forward kinematics of
/// the chain (each joint turns about its module's axis: pitch for vertical modules, yaw for
/// lateral ones, in the given orientation). Returns module_count() + 1 points, head end first,
/// expressed in a frame whose origin is the body's centroid and whose x axis runs from the tail
/// end to the head end (so the shape view does not drift or spin as the body moves).
///
/// The chain is locomotion.md's, started at the head end in the head module's frame:
/// frame_{n+1} = frame_n * translate(-module_length_m along x) * rotate(axis_n, angle_n). So module
/// n is a link whose joint sits at its tail end: point n + 1 is joint n, which turns everything
/// behind it. Signs are right-hand rotations about the link's own axes:
/// - vertical: about y (left); a positive angle lifts the modules behind the joint, so a constant
///   positive angle bends the body concave up (both ends raised, centre of curvature above);
/// - lateral: about z (up); a positive angle swings the modules behind the joint to the robot's
///   right (-y), so a constant positive angle curves the body to the right as it is followed
///   head first (centre of curvature on the right).
/// With these signs the rolling gait with delta = +90 deg rolls toward -y, as in locomotion.md.
/// On its side each module turns about the axis of its current role (RobotModel::axis_of) with
/// the same signs: the console swaps roles, not signs. The last module has no link behind its
/// joint, so its angle does not change the shape. Angles missing from a short span, and
/// non-finite ones, are drawn straight.
///
/// The frame: the origin is the centroid of the points. x is the body's mean direction from tail
/// to head, the least-squares slope of the points against their index: sum over i of
/// (N/2 - i) * (p_i - centroid). It weighs every point, so it turns smoothly and cannot flip as a
/// wave travels (the head-to-tail chord wags with the ends; a principal axis can swap or change
/// sign). z is the mean of the links' up axes with its x part removed (the body's up on average,
/// steadier than the head's own), and y = z cross x. Fallbacks for degenerate (coiled) shapes: the
/// chord, then the head's forward axis, for x; the mean left axis for y. The frame comes from the
/// shape alone: a body that rolls about its length (rolling, partly sidewinding) rolls in it too.
/// Alternating pitch and yaw make a pose with constant angles on both axes a flat helix: nearly,
/// not exactly, a planar arc.
std::vector<Point3> backbone(const RobotModel& robot, std::span<const double> angles_deg,
                             Orientation orientation = Orientation::Upright);

}  // namespace snake
