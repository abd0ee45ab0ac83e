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

std::vector<BusSpec> RobotModel::bus_layout() const {
  if (!buses.empty()) return buses;
  BusSpec only;
  only.baud = baud;
  only.protocol_version = protocol_version;
  for (std::size_t m = 0; m < modules.size(); ++m) only.modules.push_back(m);
  return {only};
}

RobotModel RobotModel::part_for_bus(const BusSpec& bus) const {
  RobotModel part = *this;
  part.modules.clear();
  for (std::size_t m : bus.modules) {
    if (m < modules.size()) part.modules.push_back(modules[m]);
  }
  part.baud = bus.baud;
  part.protocol_version = bus.protocol_version;
  BusSpec own = bus;
  own.modules.clear();
  for (std::size_t m = 0; m < part.modules.size(); ++m) own.modules.push_back(m);
  part.buses = {own};
  return part;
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
