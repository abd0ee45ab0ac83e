#include "snake/gait/preflight.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "test_robot.hpp"

using namespace snake;
using Catch::Matchers::WithinAbs;

TEST_CASE("Pre-flight finds the peak joint speed of a cycle", "[gait]") {
  const RobotModel robot = testing::test_robot(16, 240.0);
  const GaitSpec gait = testing::two_axis_gait({30, 45, 180, 0}, {10, 45, 180, 0});
  const PreflightReport r = preflight(gait, robot);
  CHECK_THAT(r.cycle_s, WithinAbs(2.0, 1e-12));
  CHECK_THAT(r.peak_speed_deg_s, WithinAbs(30.0 * M_PI, 0.05));  // A * omega
  CHECK(robot.axis_of(r.peak_speed_module, Orientation::Upright) == Axis::Vertical);
  CHECK(r.speed_ok());
  CHECK(r.clamped.empty());
  CHECK(r.ok());
}

TEST_CASE("Pre-flight flags a gait faster than the robot's servos", "[gait]") {
  const RobotModel slow = testing::test_robot(16, 50.0);
  const GaitSpec gait = testing::two_axis_gait({30, 45, 180, 0}, {0, 0, 0, 0});
  const PreflightReport r = preflight(gait, slow);
  CHECK_FALSE(r.speed_ok());
  CHECK_FALSE(r.ok());
}

TEST_CASE("Pre-flight reports each clamped joint with its worst overshoot", "[gait]") {
  const RobotModel robot = testing::test_robot(16);
  const GaitSpec gait = testing::two_axis_gait({100, 45, 180, 0}, {0, 0, 0, 0});
  const PreflightReport r = preflight(gait, robot);
  REQUIRE(r.clamped.size() == 8);  // every vertical module reaches +-100
  for (const auto& c : r.clamped) {
    CHECK(c.module % 2 == 0);
    CHECK_THAT(std::abs(c.worst_raw_deg), WithinAbs(100.0, 0.01));
    CHECK(std::abs(c.limit_deg) == 90.0);
    // sin exceeds 0.9 during 2 * acos(0.9) / pi of a cycle: 28.7 %.
    CHECK_THAT(c.fraction_clamped, WithinAbs(2.0 * std::acos(0.9) / M_PI, 0.01));
  }
  CHECK_FALSE(r.ok());
}

TEST_CASE("The cycle of waves with different frequencies is their common period", "[gait]") {
  CHECK(gait_cycle_s(testing::two_axis_gait({10, 45, -180, 0}, {29, 22.5, -90, 0})) == Approx(4.0));
  CHECK(gait_cycle_s(testing::two_axis_gait({10, 45, 120, 0}, {29, 22.5, 180, 0})) == Approx(6.0));
  CHECK(gait_cycle_s(testing::two_axis_gait({10, 45, 0, 0}, {29, 22.5, 0, 0})) == 0.0);
}

TEST_CASE("A static pose is checked once", "[gait]") {
  const RobotModel robot = testing::test_robot(16);
  const GaitSpec gait = testing::two_axis_gait({0, 0, 0, 0}, {0, 0, 0, 0}, 0.0, 95.0);
  const PreflightReport r = preflight(gait, robot);
  CHECK(r.cycle_s == 0.0);
  CHECK(r.samples == 1);
  CHECK(r.peak_speed_deg_s == 0.0);
  CHECK(r.clamped.size() == 8);
}
