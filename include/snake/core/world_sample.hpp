#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "snake/core/point3.hpp"

namespace snake {

/// Where the dry run's simulated body is on the ground and what the ground does to it: the output
/// of the locomotion model (kinematics/locomotion.hpp) each time it steps, carried by the dry
/// run's bus (ServoBus::world()), the loop's state, the recording and the views. A real robot has
/// none (valid stays false).
///
/// World frame: fixed to the ground, z up, the ground at z = 0; at the start the body's centre of
/// mass is at (0, 0) and its mean axis (tail to head) points along +x, so +y is the robot's left
/// at the start.
///
/// Sized once (resize()); copying a sample into one of the same size does not allocate.
struct WorldSample {
  bool valid = false;  ///< false: no model (a real robot) or not stepped yet
  double t_s = 0.0;    ///< model time of this sample (the bus's clock)

  // ---- The body as a whole -------------------------------------------------------------------
  double x_m = 0.0;  ///< centre of mass on the ground
  double y_m = 0.0;
  /// The body's mean axis (tail to head) on the ground, degrees counter-clockwise from +x,
  /// unwrapped: it keeps counting past 180 as the body turns (rotate in place shows +219 after
  /// 10 s), so a heading change is a difference of two samples. Wrap it for display.
  double heading_deg = 0.0;
  double speed_m_s = 0.0;   ///< ground speed of the centre of mass, smoothed over about 1 s
  double distance_m = 0.0;  ///< path length the centre of mass has travelled since the start
  /// Mechanical energy the joints have put in since the start (sum of |torque x joint speed|
  /// over time), joules: cost of transport = energy / (mass x distance).
  double energy_j = 0.0;

  // ---- Per module (module 0 = head) ----------------------------------------------------------
  /// The backbone in the world frame: module_count() + 1 joint points, head end first (as
  /// backbone() orders them), z the height of the centreline above the ground.
  std::vector<Point3> body;
  /// 1 where the module touches the ground (bears load).
  std::vector<std::uint8_t> contact;
  /// The share of the body's weight each module carries (0..1, summing to 1).
  std::vector<double> normal_share;
  /// The torque each joint's motor holds against gravity and friction, N m, signed like the
  /// joint angle (quasi-static: RMS values mean something, single peaks less).
  std::vector<double> joint_torque_nm;

  void resize(std::size_t modules) {
    body.assign(modules + 1, Point3{});
    contact.assign(modules, 0);
    normal_share.assign(modules, 0.0);
    joint_torque_nm.assign(modules, 0.0);
  }
  std::size_t modules() const { return contact.size(); }
};

}  // namespace snake
