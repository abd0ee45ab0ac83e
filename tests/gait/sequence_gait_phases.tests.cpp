// Gait phases of a sequence: the move into the gait, running it for a time, for cycles or until
// the operator ends it, derating, and the keyframe phase after it starting where the gait ended.
#include <catch2/catch.hpp>

#include <vector>

#include "sequence_fixtures.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/preflight.hpp"
#include "snake/gait/sequence_player.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::WithinAbs;

namespace {

/// The gait's pose at gait time `t_s`, derated by `factor`.
std::vector<double> gait_pose(const RobotModel& robot, const GaitSpec& gait, double t_s,
                              double factor = 1.0) {
  const GaitSampler sampler(robot);
  GaitFrame frame(robot.module_count());
  sampler.sample(gait, phase_at(gait, t_s), Orientation::Upright, frame, factor);
  return frame.desired_deg;
}

void check_pose(const std::vector<double>& pose, const std::vector<double>& expected,
                double margin = 1e-9) {
  REQUIRE(pose.size() == expected.size());
  for (std::size_t j = 0; j < pose.size(); ++j) CHECK_THAT(pose[j], WithinAbs(expected[j], margin));
}

}  // namespace

TEST_CASE("A timed gait phase: a move into its start, the gait on its own time, then on",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  const GaitSpec gait = slow_wave();
  const SequenceSpec spec =
      sequence({keyframe_phase("start", {key(all(5), 1)}),
                gait_phase("crawl", gait, GaitPhaseEnd::Time, 3.0),
                keyframe_phase("after", {key(all(10), 1)}, Interpolation::Linear)});
  SequencePlayer player(robot, spec);
  CHECK(player.planned_s() == Approx(1.0 + 3.0 + 1.0));
  Driver drive(player);
  drive.run(0.5);
  SequenceStatus s = player.status();
  CHECK(s.gait_phase);
  CHECK(s.phase == 1);
  CHECK(s.phase_left_s == Approx(3.5));
  drive.run(0.5);  // the move's end is the gait's start (its transition_s: 1 s)
  check_pose(drive.pose, gait_pose(robot, gait, 0.0), 1e-9);
  drive.run(1.5);
  check_pose(drive.pose, gait_pose(robot, gait, 1.5), 1e-9);
  CHECK(player.status().phase_left_s == Approx(1.5));
  drive.run(1.5);
  const std::vector<double> end = gait_pose(robot, gait, 3.0);
  check_pose(drive.pose, end, 1e-9);
  drive.step(0.01);  // the keyframe phase starts from where the gait ended: no jump
  CHECK(player.status().phase == 2);
  for (std::size_t j = 0; j < 4; ++j) CHECK(std::abs(drive.pose[j] - end[j]) < 0.01 * 228.0);
  drive.run(1.0, 0.01);
  check_pose(drive.pose, all(10));
  CHECK(player.finished());
}

TEST_CASE("A gait phase of cycles lasts that many of the gait's cycles", "[sequence]") {
  const RobotModel robot = test_robot(4);
  const GaitSpec gait = slow_wave();
  REQUIRE(gait_cycle_s(gait) == Approx(4.0));
  const SequenceSpec spec = sequence({gait_phase("crawl", gait, GaitPhaseEnd::Cycles, 2.0, true),
                                      keyframe_phase("after", {key(all(10), 1)})});
  SequencePlayer player(robot, spec);
  Driver drive(player);
  check_pose(drive.pose, gait_pose(robot, gait, 0.0));  // a first gait phase starts at once
  drive.run(7.9, 0.01);
  CHECK(player.status().mode == SequenceMode::Moving);
  check_pose(drive.pose, gait_pose(robot, gait, 7.9), 1e-6);
  drive.run(1.0, 0.01);
  CHECK(player.status().mode == SequenceMode::Waiting);  // a gate after the gait
  CHECK_THAT(player.time_s(), WithinAbs(8.0, 1e-9));
  check_pose(drive.pose, gait_pose(robot, gait, 8.0), 1e-6);
  CHECK(player.gate(SequenceGate::Next).done);
  drive.run(2.0, 0.01);
  check_pose(drive.pose, all(10));
}

TEST_CASE("An operator-ended gait phase runs until sequence.next", "[sequence]") {
  const RobotModel robot = test_robot(4);
  const GaitSpec gait = slow_wave();
  const SequenceSpec spec = sequence({keyframe_phase("start", {key(all(0), 1)}),
                                      gait_phase("cross", gait, GaitPhaseEnd::Operator, 0.0),
                                      keyframe_phase("after", {key(all(10), 1)})});
  SequencePlayer player(robot, spec);
  CHECK(player.planned_s() == Approx(1.0 + 1.0));  // the operator's part not counted
  Driver drive(player);
  drive.run(101.0, 0.01);
  SequenceStatus s = player.status();
  CHECK(s.phase == 1);
  CHECK(s.mode == SequenceMode::Moving);
  CHECK(s.phase_left_s < 0.0);
  check_pose(drive.pose, gait_pose(robot, gait, 100.0), 1e-6);
  REQUIRE(player.gate(SequenceGate::Next).done);  // ends it
  CHECK(player.status().phase == 2);
  drive.run(2.0, 0.01);
  check_pose(drive.pose, all(10));
  CHECK(player.finished());
}

TEST_CASE("Derating scales a gait phase's waves, not the keyframe poses", "[sequence]") {
  const RobotModel robot = test_robot(4);
  GaitSpec gait = slow_wave(30.0);
  gait.axis(Axis::Vertical).offset_deg = 10.0;
  const SequenceSpec spec = sequence({keyframe_phase("start", {key(all(25), 1)}),
                                      gait_phase("crawl", gait, GaitPhaseEnd::Time, 4.0),
                                      keyframe_phase("after", {key(all(-25), 1)})});
  SequencePlayer player(robot, spec);
  Driver drive(player);
  drive.amplitude = 0.5;
  drive.step(0.0);
  check_pose(drive.pose, all(25));  // a keyframe: not scaled
  drive.run(2.5);                   // the 1 s move, then 1.5 s into the gait itself
  check_pose(drive.pose, gait_pose(robot, gait, 1.5, 0.5), 1e-9);
  drive.run(4.0);
  check_pose(drive.pose, all(-25));
}

TEST_CASE("The move into a gait is stretched to the joint speed", "[sequence]") {
  const RobotModel robot = test_robot(4, 120.0);
  GaitSpec gait = slow_wave(10.0);
  gait.axis(Axis::Vertical).offset_deg = 80.0;
  gait.transition_s = 0.05;
  const SequenceSpec spec = sequence({keyframe_phase("start", {key(all(-80), 1)}),
                                      gait_phase("crawl", gait, GaitPhaseEnd::Time, 1.0)});
  SequencePlayer player(robot, spec);
  Driver drive(player);
  // Module 2 goes from -80 to 80 + 10 = 90, at rest at both ends: 1.5 * 170 / (0.95 * 120) s.
  const double needed = 1.5 * 170.0 / (0.95 * 120.0);
  CHECK(player.planned_s() == Approx(needed + 1.0));
  const double peak = drive.peak_speed(needed + 1.0, 0.0002);
  CHECK(peak <= 0.95 * 120.0 * (1 + 1e-6));
  CHECK(peak >= 0.95 * 0.95 * 120.0);
}

TEST_CASE("A looping sequence that starts with a gait moves back into the gait's start",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  const GaitSpec gait = slow_wave();
  const SequenceSpec spec =
      sequence({gait_phase("crawl", gait, GaitPhaseEnd::Time, 2.0),
                keyframe_phase("pose", {key(all(30), 1)}, Interpolation::Linear)},
               true);
  SequencePlayer player(robot, spec);
  Driver drive(player);
  drive.run(3.0, 0.01);
  check_pose(drive.pose, all(30), 1e-9);
  drive.run(0.5, 0.01);  // half of the gait's 1 s transition back into its start
  SequenceStatus s = player.status();
  CHECK(s.phase == 0);
  CHECK(s.gait_phase);
  drive.run(0.5, 0.01);
  check_pose(drive.pose, gait_pose(robot, gait, 0.0), 1e-6);
  drive.run(1.0, 0.01);
  check_pose(drive.pose, gait_pose(robot, gait, 1.0), 1e-6);
  CHECK_FALSE(player.finished());
}
