// A sequence's parameters: keyframe expressions re-planned at a new value, applied only at a
// phase boundary (or at once while nothing moves), and values that would make an angle not finite
// refused.
#include <catch2/catch.hpp>

#include <vector>

#include "sequence_fixtures.hpp"
#include "snake/gait/sequence_player.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::WithinAbs;

namespace {

const std::vector<std::string> kNames{"h"};

/// Lift to h, then reach to 2 h; "asin(h / 30)" is not finite past h = 30.
SequenceSpec stairs(bool gate = false) {
  SequenceParam h{"h", 20.0, {10.0, 40.0, 1.0}};
  return sequence(
      {keyframe_phase("lift",
                      {key(all(0), 1), key_expr({"h", "h / 2", "asin(h / 30)", "0"}, kNames, 1)},
                      Interpolation::Linear, gate),
       keyframe_phase("reach", {key_expr({"2 * h", "0", "0", "0"}, kNames, 1)},
                      Interpolation::Linear)},
      false, {h});
}

}  // namespace

TEST_CASE("A parameter set before the start applies at once and re-plans the expressions",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, stairs());
  REQUIRE(player.param_count() == 1);
  CHECK(player.param_value(0) == 20.0);
  Driver drive(player);
  REQUIRE(player.set_param(0, 30.0));
  CHECK(player.param_value(0) == 30.0);
  CHECK(player.param_target(0) == 30.0);
  drive.run(1.0);
  CHECK_THAT(drive.pose[0], WithinAbs(30.0, 1e-9));
  CHECK_THAT(drive.pose[1], WithinAbs(15.0, 1e-9));
  CHECK_THAT(drive.pose[2], WithinAbs(90.0, 1e-9));  // asin(1)
  drive.run(1.0);
  CHECK_THAT(drive.pose[0], WithinAbs(60.0, 1e-9));
}

TEST_CASE("A parameter set mid-phase waits for the next phase boundary", "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, stairs());
  Driver drive(player);
  drive.run(0.5);
  REQUIRE(player.set_param(0, 25.0));
  CHECK(player.param_value(0) == 20.0);  // not yet
  CHECK(player.param_target(0) == 25.0);
  drive.run(0.45);
  CHECK_THAT(drive.pose[0], WithinAbs(19.0, 1e-9));  // this phase as it was planned
  CHECK(player.param_value(0) == 20.0);
  drive.run(0.1);  // over the boundary: applied, the next phase at the new value
  CHECK(player.param_value(0) == 25.0);
  drive.run(1.0);
  CHECK_THAT(drive.pose[0], WithinAbs(50.0, 1e-9));
}

TEST_CASE("A parameter set at a gate applies at once, without moving the robot", "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, stairs(true));
  Driver drive(player);
  drive.run(2.0);
  REQUIRE(player.status().mode == SequenceMode::Waiting);
  const std::vector<double> held = drive.pose;
  REQUIRE(player.set_param(0, 15.0));
  CHECK(player.param_value(0) == 15.0);
  drive.run(1.0);
  CHECK(drive.pose == held);  // still waiting where it was
  REQUIRE(player.gate(SequenceGate::Next).done);
  drive.run(1.0);
  CHECK_THAT(drive.pose[0], WithinAbs(30.0, 1e-9));
  CHECK_THAT(drive.pose[2], WithinAbs(0.0, 1e-9));  // from where it waited, on to the new pose
}

TEST_CASE("A parameter value that makes a keyframe angle not finite is refused", "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, stairs());
  Driver drive(player);
  CHECK_FALSE(player.set_param(0, 35.0));  // asin(35 / 30)
  CHECK(player.param_target(0) == 20.0);
  CHECK(player.param_value(0) == 20.0);
  CHECK_FALSE(player.set_param(0, std::nan("")));
  CHECK_FALSE(player.set_param(1, 20.0));  // no such parameter
  CHECK(player.param_target(0) == 20.0);
  drive.run(1.0);
  CHECK_THAT(drive.pose[0], WithinAbs(20.0, 1e-9));
}

TEST_CASE("A new parameter value re-plans the moves' stretching", "[sequence]") {
  const RobotModel robot = test_robot(4, 100.0);
  SequenceParam h{"h", 10.0, {10.0, 80.0, 1.0}};
  const SequenceSpec spec = sequence(
      {keyframe_phase("lift", {key(all(0), 1), key_expr({"h", "0", "0", "0"}, kNames, 0.5)})},
      false, {h});
  CHECK(preflight_sequence(spec, robot).stretched.empty());
  const SequencePreflight tall = preflight_sequence(spec, robot, std::vector<double>{80.0});
  REQUIRE(tall.stretched.size() == 1);
  CHECK(tall.stretched[0].needed_s == Approx(1.5 * 80.0 / 95.0));
  SequencePlayer player(robot, spec);
  CHECK(player.planned_s() == Approx(0.5));
  REQUIRE(player.set_param(0, 80.0));
  CHECK(player.planned_s() == Approx(1.5 * 80.0 / 95.0));
  CHECK(player.status().stretched);
  Driver drive(player);
  CHECK(drive.peak_speed(2.0, 0.0002) <= 95.0 * (1 + 1e-6));
  CHECK_THAT(drive.pose[0], WithinAbs(80.0, 1e-9));
}

TEST_CASE("A parameter set while paused mid-move applies at once and the move rejoins smoothly",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, stairs());
  Driver drive(player);
  drive.run(0.5);
  REQUIRE(player.gate(SequenceGate::Pause).done);
  const std::vector<double> frozen = drive.pose;
  REQUIRE(player.set_param(0, 30.0));
  CHECK(player.param_value(0) == 30.0);  // at once: paused
  drive.run(1.0);
  CHECK(drive.pose == frozen);  // a re-plan does not move a paused robot
  REQUIRE(player.gate(SequenceGate::Pause).done);
  std::vector<double> before = drive.pose;
  for (int i = 0; i < 500; ++i) {
    drive.step(0.001);
    for (std::size_t j = 0; j < 4; ++j) CHECK(std::abs(drive.pose[j] - before[j]) < 0.001 * 228.0);
    before = drive.pose;
  }
  CHECK_THAT(drive.pose[0], WithinAbs(30.0, 1e-6));  // on to the re-planned keyframe
  CHECK_THAT(drive.pose[2], WithinAbs(90.0, 1e-6));
  drive.run(1.1);
  CHECK_THAT(drive.pose[0], WithinAbs(60.0, 1e-9));
}
