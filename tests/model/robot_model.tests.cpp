#include "snake/model/robot_model.hpp"

#include <catch2/catch.hpp>

using namespace snake;

TEST_CASE("Axes alternate and swap when the robot is on its side", "[model]") {
  RobotModel robot;
  robot.modules.resize(4);
  CHECK(robot.axis_of(0, Orientation::Upright) == Axis::Vertical);
  CHECK(robot.axis_of(1, Orientation::Upright) == Axis::Lateral);
  CHECK(robot.axis_of(0, Orientation::OnSide) == Axis::Lateral);
  CHECK(robot.axis_of(3, Orientation::OnSide) == Axis::Vertical);
  robot.even_module_axis = Axis::Lateral;
  CHECK(robot.axis_of(0, Orientation::Upright) == Axis::Lateral);
  CHECK(robot.axis_of(0, Orientation::OnSide) == Axis::Vertical);
}

TEST_CASE("Zero offset and direction map joint angles to servo angles and back", "[model]") {
  RobotModel robot;
  robot.modules.push_back(ModuleSpec{1, 10.0, -1, -90, 90});
  CHECK(robot.joint_to_servo_deg(0, 30.0) == Approx(-20.0));
  CHECK(robot.servo_to_joint_deg(0, -20.0) == Approx(30.0));
  CHECK(robot.servo_to_joint_deg(0, robot.joint_to_servo_deg(0, -47.5)) == Approx(-47.5));
}
