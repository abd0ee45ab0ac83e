// The robot profile: module axes, joint/servo angle conversions, names.
#include "snake/model/robot_model.hpp"

namespace snake {

const char* axis_name(Axis axis) {
  return axis == Axis::Vertical ? "vertical" : "lateral";
}

char axis_letter(Axis axis) {
  return axis == Axis::Vertical ? 'V' : 'L';
}

const char* stop_policy_name(StopPolicy policy) {
  return policy == StopPolicy::Hold ? "hold" : "limp";
}

Axis RobotModel::axis_of(std::size_t index, Orientation orientation) const {
  const Axis other = even_module_axis == Axis::Vertical ? Axis::Lateral : Axis::Vertical;
  Axis upright = (index % 2 == 0) ? even_module_axis : other;
  if (orientation == Orientation::Upright) return upright;
  return upright == Axis::Vertical ? Axis::Lateral : Axis::Vertical;
}

double RobotModel::joint_to_servo_deg(std::size_t index, double joint_deg) const {
  const ModuleSpec& m = modules[index];
  return m.zero_offset_deg + m.direction * joint_deg;
}

double RobotModel::servo_to_joint_deg(std::size_t index, double servo_deg) const {
  const ModuleSpec& m = modules[index];
  return (servo_deg - m.zero_offset_deg) * m.direction;
}

}  // namespace snake
