#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace snake {

/// Which way a module bends the body. With the robot upright, vertical modules lift it (pitch) and
/// lateral modules swing it left and right (yaw).
enum class Axis { Vertical, Lateral };

/// Whether the robot lies as built or has rolled a quarter turn onto its side, which swaps the
/// roles of the vertical and lateral modules.
enum class Orientation { Upright, OnSide };

/// What the servos do on an emergency stop: keep torque and hold the pose, or cut torque.
enum class StopPolicy { Hold, Limp };

const char* axis_name(Axis axis);  ///< "vertical" / "lateral"
char axis_letter(Axis axis);       ///< 'V' / 'L'
const char* stop_policy_name(StopPolicy policy);

/// One joint of the chain and the servo that drives it.
struct ModuleSpec {
  int servo_id = 0;
  /// Servo angle that corresponds to a straight joint, in degrees (mechanical assembly offset).
  double zero_offset_deg = 0.0;
  /// +1 or -1: whether a positive joint angle is a positive servo angle.
  int direction = 1;
  double min_deg = -90.0;  ///< joint limit, degrees
  double max_deg = 90.0;
};

/// A robot profile: everything about the hardware, loaded once from robots/*.toml and immutable.
/// Internal units are SI except angles, which stay in degrees (the unit operators tune in).
struct RobotModel {
  std::string name;
  std::string description;
  std::string source_path;                 ///< file it was loaded from, for messages
  std::vector<ModuleSpec> modules;         ///< index 0 is the head
  Axis even_module_axis = Axis::Vertical;  ///< role of modules 0, 2, 4... when upright
  double module_length_m = 0.057;
  double module_mass_kg = 0.16;
  /// Radius of a module's round shell, metres: how far the ground is below the centreline.
  double module_radius_m = 0.025;
  /// Width of the flat bottom a module rests on (its skin pressed flat, or two shells side by
  /// side), metres; 0 is a round shell on a point (kinematics/locomotion.hpp).
  double module_footprint_m = 0.02;
  /// Coulomb friction of the modules' skin on the reference floor, for slip along a module's
  /// axis and across it (the dry run's locomotion model; a terrain file overrides both).
  double friction_along = 0.5;
  double friction_across = 0.5;
  double max_joint_speed_deg_s = 240.0;
  double max_joint_accel_deg_s2 = 3000.0;
  StopPolicy stop_policy = StopPolicy::Hold;

  std::string servo_model = "xm430-w350";
  double temperature_limit_c = 70.0;  ///< console's own limit, below the firmware's
  double current_limit_ma = 1500.0;

  double protocol_version = 2.0;
  int baud = 1000000;

  std::size_t module_count() const { return modules.size(); }

  /// The role of module `index` in the given orientation.
  Axis axis_of(std::size_t index, Orientation orientation) const;

  /// Servo angle (degrees) that realises joint angle `joint_deg` on module `index`.
  double joint_to_servo_deg(std::size_t index, double joint_deg) const;
  /// Joint angle (degrees) measured by servo angle `servo_deg` on module `index`.
  double servo_to_joint_deg(std::size_t index, double servo_deg) const;
};

}  // namespace snake
