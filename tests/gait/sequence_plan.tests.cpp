// The plan of a keyframe sequence: interpolation, continuity, the joint-speed bound and its
// stretching, limits, finiteness, and the pre-flight's findings.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "sequence_fixtures.hpp"
#include "snake/gait/sequence_player.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::WithinAbs;

namespace {

/// The pose of a fresh player of `spec` at time `t_s` (one step from time 0: exact).
std::vector<double> pose_at(const SequenceSpec& spec, const RobotModel& robot, double t_s) {
  SequencePlayer player(robot, spec);
  std::vector<double> pose(robot.module_count());
  player.step(0.0, Orientation::Upright, 1.0, pose);
  player.step(t_s, Orientation::Upright, 1.0, pose);
  return pose;
}

/// Joint j's velocity just before and just after `t_s` (finite differences of width h).
std::pair<double, double> velocities_around(const SequenceSpec& spec, const RobotModel& robot,
                                            double t_s, std::size_t j, double h = 1e-5) {
  const double before = pose_at(spec, robot, t_s - h)[j];
  const double at = pose_at(spec, robot, t_s)[j];
  const double after = pose_at(spec, robot, t_s + h)[j];
  return {(at - before) / h, (after - at) / h};
}

}  // namespace

TEST_CASE("Linear keyframes: constant speed per move, each keyframe on time", "[sequence]") {
  const RobotModel robot = test_robot(4);
  const SequenceSpec spec = sequence({keyframe_phase(
      "wave", {key(all(0), 1), key(all(30), 1), key(all(-30), 2)}, Interpolation::Linear)});
  CHECK_THAT(pose_at(spec, robot, 0.0)[0], WithinAbs(0.0, 1e-12));  // starts at the first keyframe
  CHECK_THAT(pose_at(spec, robot, 0.25)[0], WithinAbs(7.5, 1e-9));
  CHECK_THAT(pose_at(spec, robot, 1.0)[0], WithinAbs(30.0, 1e-9));
  CHECK_THAT(pose_at(spec, robot, 2.0)[2], WithinAbs(0.0, 1e-9));
  CHECK_THAT(pose_at(spec, robot, 2.5)[3], WithinAbs(-15.0, 1e-9));
  CHECK_THAT(pose_at(spec, robot, 3.0)[1], WithinAbs(-30.0, 1e-9));
  SequencePlayer player(robot, spec);
  CHECK(player.planned_s() == Approx(3.0));
}

TEST_CASE("Smooth keyframes: no velocity jump at a keyframe, rest where the motion reverses",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  // Joint 0 passes through keyframe 1 going the same way (20 deg/s, then 26.7 deg/s on average);
  // joint 1 reverses there; keyframe 2 is held.
  const SequenceSpec spec =
      sequence({keyframe_phase("reach", {key({0, 0, 0, 0}, 1), key({20, 20, 0, 5}, 1),
                                         key({60, 0, 0, 10}, 1.5, 0.5), key({30, 10, 0, 0}, 1)})});
  const auto [left0, right0] = velocities_around(spec, robot, 1.0, 0);
  CHECK(left0 > 5.0);  // a pass-through keyframe: the joint does not stop
  CHECK_THAT(right0, WithinAbs(left0, 0.01));
  const auto [left1, right1] = velocities_around(spec, robot, 1.0, 1);
  CHECK_THAT(left1, WithinAbs(0.0, 0.01));
  CHECK_THAT(right1, WithinAbs(0.0, 0.01));
  // Rest at the first keyframe, at the held one (and after its hold), and at the last.
  CHECK_THAT(velocities_around(spec, robot, 1e-5, 0).second, WithinAbs(0.0, 0.01));
  CHECK_THAT(velocities_around(spec, robot, 2.5, 0).first, WithinAbs(0.0, 0.01));
  CHECK_THAT(velocities_around(spec, robot, 3.0, 0).second, WithinAbs(0.0, 0.01));
  CHECK_THAT(velocities_around(spec, robot, 4.0 - 1e-5, 0).first, WithinAbs(0.0, 0.01));
  CHECK_THAT(pose_at(spec, robot, 2.5)[0], WithinAbs(60.0, 1e-9));
  CHECK_THAT(pose_at(spec, robot, 2.9)[0], WithinAbs(60.0, 1e-9));  // held

  // Position and velocity continuous everywhere: no tick's step, nor its change, is large.
  SequencePlayer player(robot, spec);
  Driver drive(player);
  const double dt = 0.001;
  std::vector<double> before = drive.pose;
  std::vector<double> v_before(4, 0.0);
  double worst_dv = 0.0;
  for (int i = 0; i < 4200; ++i) {
    drive.step(dt);
    for (std::size_t j = 0; j < 4; ++j) {
      const double v = (drive.pose[j] - before[j]) / dt;
      worst_dv = std::max(worst_dv, std::abs(v - v_before[j]));
      v_before[j] = v;
    }
    before = drive.pose;
  }
  CHECK(worst_dv < 0.5);  // deg/s per ms: bounded acceleration, no jump
  CHECK(player.finished());
}

TEST_CASE("A move too fast for the joints is stretched to their speed, and reported",
          "[sequence]") {
  const RobotModel robot = test_robot(4, 240.0);
  const double limit = 0.95 * 240.0;
  for (const Interpolation interpolation : {Interpolation::Smooth, Interpolation::Linear}) {
    INFO((interpolation == Interpolation::Smooth ? "smooth" : "linear"));
    const SequenceSpec spec = sequence(
        {keyframe_phase("snap", {key(all(0), 1), key({0, 90, 0, -30}, 0.1)}, interpolation)});
    const SequencePreflight report = preflight_sequence(spec, robot);
    REQUIRE(report.stretched.size() == 1);
    const StretchedMove& s = report.stretched[0];
    CHECK(s.phase == 0);
    CHECK(s.keyframe == 1);
    CHECK(s.asked_s == 0.1);
    CHECK(s.module == 1);
    const double needed = (interpolation == Interpolation::Smooth ? 1.5 : 1.0) * 90.0 / limit;
    CHECK(s.needed_s == Approx(needed).epsilon(1e-6));
    CHECK(report.ok());  // slower than written, not an error
    CHECK(report.peak_joint_speed_deg_s <= limit * (1 + 1e-9));

    SequencePlayer player(robot, spec);
    CHECK(player.status().stretched);
    CHECK(player.planned_s() == Approx(needed));
    Driver drive(player);
    const double peak = drive.peak_speed(needed + 0.1, 0.0002);
    CHECK(peak <= limit * (1 + 1e-6));
    CHECK(peak >= 0.98 * limit);  // stretched no more than needed
    CHECK_THAT(drive.pose[1], WithinAbs(90.0, 1e-9));
  }
}

TEST_CASE("Fast pass-through keyframes: the sampled joint speed never exceeds the limit",
          "[sequence]") {
  const RobotModel robot = test_robot(4, 200.0);
  const double limit = 0.95 * 200.0;
  const SequenceSpec spec =
      sequence({keyframe_phase("flurry", {key({0, 0, 0, 0}, 1), key({40, -30, 10, 5}, 0.05),
                                          key({85, 20, 30, 10}, 0.05), key({-80, 60, 35, 12}, 0.1),
                                          key({-60, -60, 80, 14}, 0.02), key({0, 0, 0, 0}, 0.3)})});
  const SequencePreflight report = preflight_sequence(spec, robot);
  CHECK(report.stretched.size() == 5);
  SequencePlayer player(robot, spec);
  Driver drive(player);
  const double peak = drive.peak_speed(player.planned_s() + 0.1, 0.0001);
  CHECK(peak <= limit * (1 + 1e-6));
  CHECK(player.peak_joint_speed_deg_s() <= limit * (1 + 1e-9));
  CHECK(player.finished());
}

TEST_CASE("Stretching never shortens a move", "[sequence]") {
  const RobotModel robot = test_robot(4);
  const SequenceSpec spec =
      sequence({keyframe_phase("slow", {key(all(0), 1), key(all(10), 5.0, 1.0)})});
  const SequencePreflight report = preflight_sequence(spec, robot);
  CHECK(report.stretched.empty());
  CHECK(report.planned_s == Approx(6.0));
  CHECK(pose_at(spec, robot, 4.9)[0] < 10.0);
  CHECK_THAT(pose_at(spec, robot, 5.0)[0], WithinAbs(10.0, 1e-9));
}

TEST_CASE("Keyframe angles beyond the joint limits are clamped and reported", "[sequence]") {
  const RobotModel robot = test_robot(4);  // +-90
  const SequenceSpec spec =
      sequence({keyframe_phase("over", {key(all(0), 1), key({120, 0, -100, 0}, 2)})});
  const SequencePreflight report = preflight_sequence(spec, robot);
  REQUIRE(report.limits.size() == 2);
  CHECK(report.limits[0].module == 0);
  CHECK(report.limits[0].angle_deg == 120.0);
  CHECK(report.limits[0].limit_deg == 90.0);
  CHECK(report.limits[1].module == 2);
  CHECK(report.limits[1].limit_deg == -90.0);
  CHECK_FALSE(report.ok());
  const std::vector<double> end = pose_at(spec, robot, 3.0);
  CHECK(end[0] == 90.0);
  CHECK(end[2] == -90.0);
}

TEST_CASE("The output is always finite: angles not finite, steps and derating not finite",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  const std::vector<std::string> names{"h"};
  SequenceParam h{"h", 20.0, {0.0, 30.0, 1.0}};
  const SequenceSpec spec = sequence(
      {keyframe_phase("nan", {key(all(5), 1),
                              key_expr({"asin(h / 10)", "10", "1 / (h - 20)", "h"}, names, 1)})},
      false, {h});
  const SequencePreflight report = preflight_sequence(spec, robot);
  REQUIRE(report.not_finite.size() == 2);
  CHECK(report.not_finite[0].keyframe == 1);
  CHECK(report.not_finite[0].module == 0);
  CHECK(report.not_finite[1].module == 2);
  CHECK_FALSE(report.ok());
  CHECK(preflight_sequence(spec, robot, std::vector<double>{5.0}).not_finite.empty());

  SequencePlayer player(robot, spec);
  Driver drive(player);
  for (double dt : {0.1, std::nan(""), std::numeric_limits<double>::infinity(), -1.0, 0.5, 2.0}) {
    drive.amplitude = dt == 0.5 ? std::nan("") : 1.0;
    const double before = player.time_s();
    drive.step(dt);
    if (!std::isfinite(dt) || dt < 0) CHECK(player.time_s() == before);
    for (double a : drive.pose) CHECK(std::isfinite(a));
  }
  CHECK(drive.pose[0] == 5.0);  // the keyframe before's angle where this one is not finite
  CHECK(drive.pose[2] == 5.0);
  CHECK(drive.pose[3] == 20.0);
}

TEST_CASE("keyframe_poses evaluates every keyframe at the parameters given", "[sequence]") {
  const std::vector<std::string> names{"h"};
  SequenceParam h{"h", 20.0, {0.0, 200.0, 1.0}};
  const SequenceSpec spec = sequence(
      {keyframe_phase("a", {key(all(1), 1)}), gait_phase("g", slow_wave(), GaitPhaseEnd::Time, 1.0),
       keyframe_phase("b", {key_expr({"h", "h / 2", "asin(h / 100)", "0"}, names, 1)})},
      false, {h});
  const std::vector<KeyframePose> file = keyframe_poses(spec);
  REQUIRE(file.size() == 2);
  CHECK(file[1].phase == 2);
  CHECK(file[1].keyframe == 0);
  CHECK(file[1].angles_deg[1] == 10.0);
  const std::vector<KeyframePose> tall = keyframe_poses(spec, std::vector<double>{150.0});
  CHECK(tall[1].angles_deg[0] == 150.0);
  CHECK(std::isnan(tall[1].angles_deg[2]));
}

TEST_CASE("sample_sequence plays the real player, gates passed and operator phases timed",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  const SequenceSpec spec =
      sequence({keyframe_phase("a", {key(all(0), 1), key(all(30), 1)}, Interpolation::Linear, true),
                gait_phase("crawl", slow_wave(), GaitPhaseEnd::Operator, 0.0),
                keyframe_phase("b", {key(all(-10), 1)}, Interpolation::Linear)});
  const std::vector<std::vector<double>> rows = sample_sequence(spec, robot, 0.01, 2.0);
  SequencePlayer player(robot, spec);
  const double move_into_gait = 1.0;  // the gait's transition: 30 deg needs less
  const double length = 1.0 + move_into_gait + 2.0 + 1.0;
  CHECK(static_cast<double>(rows.size()) == Approx(length / 0.01 + 1).margin(3));
  CHECK_THAT(rows.front()[0], WithinAbs(0.0, 1e-12));
  CHECK_THAT(rows[100][0], WithinAbs(30.0, 1e-9));
  CHECK_THAT(rows.back()[0], WithinAbs(-10.0, 1e-9));
  CHECK(sample_sequence(spec, robot, 0.0).empty());

  // A loop is sampled once round, its move back to the start included.
  const SequenceSpec loop = sequence(
      {keyframe_phase("a", {key(all(0), 0.5), key(all(30), 1)}, Interpolation::Linear)}, true);
  const std::vector<std::vector<double>> round = sample_sequence(loop, robot, 0.01);
  CHECK(static_cast<double>(round.size()) == Approx(151).margin(2));
  CHECK_THAT(round.back()[0], WithinAbs(0.0, 0.31));  // within one step of the start
}

TEST_CASE("The pre-flight reports gait phases whose gait fails its own check", "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePhase unresolved = gait_phase("lost", slow_wave(), GaitPhaseEnd::Time, 1.0);
  unresolved.gait.reset();  // a gait name the folder did not have
  const SequenceSpec spec =
      sequence({keyframe_phase("a", {key(all(0), 1)}),
                gait_phase("fine", slow_wave(), GaitPhaseEnd::Time, 1.0),
                gait_phase("wild", slow_wave(120.0), GaitPhaseEnd::Time, 1.0), unresolved});
  const SequencePreflight report = preflight_sequence(spec, robot);
  CHECK(report.gait_phases_failing == std::vector<std::size_t>{2, 3});
  CHECK_FALSE(report.ok());
  // The unresolved one holds a straight body for its time: still finite, still ends.
  SequencePlayer player(robot, spec);
  Driver drive(player);
  drive.run(10.0, 0.01);
  CHECK(player.finished());
  for (double a : drive.pose) CHECK(a == 0.0);
}

TEST_CASE("Status: phase, keyframe, time left and progress by planned time", "[sequence]") {
  const RobotModel robot = test_robot(4);
  const SequenceSpec spec =
      sequence({keyframe_phase("first", {key(all(0), 1), key(all(10), 1, 1.0), key(all(20), 2)},
                               Interpolation::Linear),
                keyframe_phase("a rather long phase name that is truncated", {key(all(0), 4)},
                               Interpolation::Linear)});
  SequencePlayer player(robot, spec);
  CHECK(player.planned_s() == Approx(8.0));
  Driver drive(player);
  SequenceStatus s = player.status();
  CHECK(s.active);
  CHECK(s.phase_count == 2);
  CHECK(s.keyframe_count == 3);
  CHECK(s.phase_left_s == Approx(4.0));
  CHECK(s.progress == 0.0);
  drive.run(1.5);
  s = player.status();
  CHECK(s.mode == SequenceMode::Holding);
  CHECK(s.keyframe == 1);
  CHECK(s.phase_left_s == Approx(2.5));
  CHECK(s.progress == Approx(1.5 / 8.0));
  drive.run(3.5);
  s = player.status();
  CHECK(s.phase == 1);
  CHECK(s.keyframe == 0);
  CHECK(s.phase_left_s == Approx(3.0));
  CHECK(s.progress == Approx(5.0 / 8.0));
  CHECK(std::string(s.phase_name.data()) == "a rather long phase name that i");  // 31 + NUL
  double last = s.progress;
  for (int i = 0; i < 40; ++i) {
    drive.step(0.1);
    CHECK(player.status().progress >= last);
    last = player.status().progress;
  }
  CHECK(last == 1.0);
}

TEST_CASE("Smooth moves stay within the robot's joint acceleration too: the limiter never cuts",
          "[sequence]") {
  // 20 deg asked in 10 ms: 1.5 d / v needs 0.13 s at 228 deg/s, but the Hermite's acceleration
  // at its ends, 6 d / T^2, would then be ~7000 deg/s^2 against the robot's 3000.
  RobotModel robot = test_robot(4, 240.0);
  robot.max_joint_accel_deg_s2 = 3000.0;
  const double accel_limit = 0.95 * 3000.0;
  const SequenceSpec spec = sequence(
      {keyframe_phase("snap", {key(all(0.0), 1), key(all(20.0), 0.01), key(all(-10.0), 0.01)})});
  SequencePlayer player(robot, spec);
  Driver drive(player);
  const double dt = 0.0005;
  std::vector<std::vector<double>> poses = drive.run(player.planned_s() + 0.05, dt);
  double peak_accel = 0.0;
  for (std::size_t i = 2; i < poses.size(); ++i) {
    for (std::size_t j = 0; j < 4; ++j) {
      const double a = (poses[i][j] - 2.0 * poses[i - 1][j] + poses[i - 2][j]) / (dt * dt);
      peak_accel = std::max(peak_accel, std::abs(a));
    }
  }
  CHECK(peak_accel <= accel_limit * 1.01);  // finite differences of a cubic: ~exact
  CHECK(peak_accel > 0.8 * accel_limit);    // and stretched no more than needed
  CHECK(player.finished());
}
