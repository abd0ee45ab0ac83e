// What the control tests share: a small robot, a sine gait and commands built in one line.
#pragma once

#include <string_view>

#include "snake/control/actions.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::test {

/// `modules` modules with ids 1.., +-90 degree limits, 240 deg/s, 3000 deg/s^2, 70 C, 1.5 A.
inline RobotModel small_robot(int modules = 8, StopPolicy policy = StopPolicy::Hold) {
  RobotModel r;
  r.name = "test";
  for (int n = 0; n < modules; ++n) r.modules.push_back(ModuleSpec{n + 1, 0.0, 1, -90.0, 90.0});
  r.max_joint_speed_deg_s = 240.0;
  r.max_joint_accel_deg_s2 = 3000.0;
  r.stop_policy = policy;
  r.temperature_limit_c = 70.0;
  r.current_limit_ma = 1500.0;
  return r;
}

/// A two-axis sine gait: both waves at `amplitude`, 45 deg per module, `temporal` deg/s.
inline GaitSpec sine_gait(const char* name, double amplitude, double lateral_phase = 45.0,
                          double temporal = 180.0, double transition_s = 0.5) {
  GaitSpec g;
  g.name = name;
  g.transition_s = transition_s;
  g.axis(Axis::Vertical).base = {amplitude, 45, temporal, 0};
  g.axis(Axis::Lateral).base = {amplitude, 45, temporal, lateral_phase};
  return g;
}

inline Command command(ActionId id, std::string_view text = {}, double value = 0.0,
                       bool held = false) {
  Command c;
  c.action = id;
  c.set_text(text);
  c.value = value;
  c.held = held;
  return c;
}

}  // namespace snake::test
