// The dry run's body on the ground seen from the control loop: the snapshot the views draw and
// the rows the recording writes carry where the body is; a bus without a model leaves it unset.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "loop_rig.hpp"
#include "snake/control/recorder.hpp"

using namespace snake;
using namespace snake::test;

TEST_CASE("The loop's snapshot carries the dry run's body: it moves while a gait runs",
          "[control]") {
  LoopRig rig(small_robot(16), {sine_gait("sidewinding", 29.0)});
  rig.tick(10);
  const WorldSample before = rig.loop.last_snapshot().world;
  REQUIRE(before.valid);
  REQUIRE(before.contact.size() == 16);
  REQUIRE(before.body.size() == 17);
  rig.arm_and_start();
  rig.tick(500);
  const WorldSample& after = rig.loop.last_snapshot().world;
  REQUIRE(after.valid);
  const double moved = std::hypot(after.x_m - before.x_m, after.y_m - before.y_m);
  INFO("moved " << moved << " m, distance " << after.distance_m);
  CHECK(moved > 0.05);
  CHECK(after.distance_m >= moved - 1e-9);
  CHECK(after.t_s > before.t_s);
  int touching = 0;
  for (const std::uint8_t c : after.contact) touching += c;
  CHECK(touching > 0);
  CHECK(touching < 16);  // sidewinding lifts part of the body off the ground
}

TEST_CASE("Without a model (real servos, --sim-no-locomotion) the snapshot has no world",
          "[control]") {
  const RobotModel robot = small_robot(8);
  SimBusOptions options;
  options.locomotion = false;
  SimBus bus(robot, options);
  ControlLoop loop(robot, {sine_gait("sidewinding", 29.0)}, bus);
  loop.start(0.0);
  for (int i = 1; i <= 20; ++i) loop.tick(0.01 * i, 0.01);
  CHECK_FALSE(loop.last_snapshot().world.valid);
}
