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

TEST_CASE("A robot without buses is one bus of every module, a part keeps only its bus's modules",
          "[model]") {
  snake::RobotModel robot;
  robot.baud = 4000000;
  for (int id = 1; id <= 6; ++id) robot.modules.push_back({id, 10.0 * id, 1, -90.0, 90.0});
  const std::vector<snake::BusSpec> single = robot.bus_layout();
  REQUIRE(single.size() == 1);
  CHECK(single[0].baud == 4000000);
  CHECK(single[0].modules == std::vector<std::size_t>{0, 1, 2, 3, 4, 5});

  snake::BusSpec tail;
  tail.port = "/dev/ttyUSB1";
  tail.baud = 1000000;
  tail.modules = {5, 3};
  robot.buses = {tail};
  const snake::RobotModel part = robot.part_for_bus(tail);
  REQUIRE(part.module_count() == 2);
  CHECK(part.modules[0].servo_id == 6);
  CHECK(part.modules[1].servo_id == 4);
  CHECK(part.baud == 1000000);
  CHECK(part.joint_to_servo_deg(1, 5.0) == Approx(45.0));
  REQUIRE(part.buses.size() == 1);
  CHECK(part.buses[0].port == "/dev/ttyUSB1");
  CHECK(part.buses[0].modules == std::vector<std::size_t>{0, 1});
}
