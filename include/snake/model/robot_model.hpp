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

/// One serial bus of the robot and the modules it carries (a profile's `[[bus]]` table). Long
/// snakes, or high rates, split their modules over several ports; each runs its cycle at once.
struct BusSpec {
  /// The serial port; empty: the one given on the command line (`--port`).
  std::string port;
  int baud = 1000000;
  double protocol_version = 2.0;  ///< 2.0 (X-series) or 1.0 (AX, MX in 1.0)
  /// Indices into RobotModel::modules (0 = head), in the order the bus addresses them. Servo ids
  /// are unique within a bus; two buses may use the same ids.
  std::vector<std::size_t> modules;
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

  /// The first (or only) bus's protocol and baud rate, kept in step with buses[0].
  double protocol_version = 2.0;
  int baud = 1000000;
  /// The buses and the modules each carries: a loaded profile has one per `[[bus]]`, or one of
  /// every module for its `[bus]` table. Empty (profiles built in code): one bus of every module
  /// at `baud` and `protocol_version` (bus_layout()).
  std::vector<BusSpec> buses;

  std::size_t module_count() const { return modules.size(); }

  /// The role of module `index` in the given orientation.
  Axis axis_of(std::size_t index, Orientation orientation) const;

  /// `buses`, or the single bus every module is on when it is empty. Never empty for a robot
  /// with modules.
  std::vector<BusSpec> bus_layout() const;
  /// The same robot seen from one of its buses: only that bus's modules, in its order, and its
  /// baud rate, protocol and port (one bus). What each bus's own driver is built on.
  RobotModel part_for_bus(const BusSpec& bus) const;

  /// Servo angle (degrees) that realises joint angle `joint_deg` on module `index`.
  double joint_to_servo_deg(std::size_t index, double joint_deg) const;
  /// Joint angle (degrees) measured by servo angle `servo_deg` on module `index`.
  double servo_to_joint_deg(std::size_t index, double servo_deg) const;
};

}  // namespace snake
