// The operator's gates on a playing sequence: waiting, next, back along the same path, pause,
// and how a sequence ends (one-shot or looping).
#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "sequence_fixtures.hpp"
#include "snake/gait/sequence_player.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::WithinAbs;

namespace {

/// A gated lift, then a smooth reach through a pass-through keyframe and a held one.
SequenceSpec lift_and_reach() {
  return sequence(
      {keyframe_phase("lift", {key(all(0), 1), key(all(20), 1)}, Interpolation::Smooth, true),
       keyframe_phase("reach", {key(all(40), 1), key({60, 50, 55, 45}, 1), key(all(70), 1, 0.5),
                                key(all(30), 1)})});
}

void check_pose(const std::vector<double>& pose, const std::vector<double>& expected,
                double margin = 1e-9) {
  REQUIRE(pose.size() == expected.size());
  for (std::size_t j = 0; j < pose.size(); ++j) CHECK_THAT(pose[j], WithinAbs(expected[j], margin));
}

}  // namespace

TEST_CASE("A gate holds the phase's last pose until sequence.next, next mid-phase is refused",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, lift_and_reach());
  Driver drive(player);
  drive.run(0.5);
  const GateOutcome early = player.gate(SequenceGate::Next);
  CHECK_FALSE(early.done);
  CHECK(std::strcmp(early.why, "not at a gate: the phase is still running") == 0);
  CHECK(player.status().mode == SequenceMode::Moving);

  drive.run(10.0, 0.01);
  SequenceStatus s = player.status();
  CHECK(s.mode == SequenceMode::Waiting);
  CHECK(s.phase == 0);
  CHECK(s.keyframe == 1);
  CHECK(s.phase_left_s == 0.0);
  CHECK(s.can_back);
  CHECK(std::strcmp(s.phase_name.data(), "lift") == 0);
  check_pose(drive.pose, all(20));
  CHECK_THAT(player.time_s(), WithinAbs(1.0, 1e-9));  // waiting does not count

  CHECK(player.gate(SequenceGate::Next).done);
  s = player.status();
  CHECK(s.mode == SequenceMode::Moving);
  CHECK(s.phase == 1);
  CHECK(s.keyframe_count == 4);
  drive.run(1.0);
  check_pose(drive.pose, all(40));
  CHECK_FALSE(player.gate(SequenceGate::Next).done);  // "reach" is no gate
}

TEST_CASE("sequence.back drives backwards along the same path and waits at the keyframe before",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, lift_and_reach());
  Driver drive(player);
  drive.run(1.0);
  REQUIRE(player.gate(SequenceGate::Next).done);
  drive.run(1.0);  // at "reach" keyframe 0 (40), passing through toward keyframe 1
  const double dt = 0.001;
  std::vector<std::vector<double>> forward{drive.pose};
  for (int i = 0; i < 700; ++i) forward.push_back(drive.step(dt));
  CHECK(player.status().keyframe == 1);

  const GateOutcome back = player.gate(SequenceGate::Back);
  REQUIRE(back.done);
  CHECK(player.status().mode == SequenceMode::Backing);
  CHECK(player.status().keyframe == 0);
  CHECK_FALSE(player.gate(SequenceGate::Next).done);  // still stepping back
  for (int i = 1; i <= 700; ++i) {
    drive.step(dt);
    INFO("back step " << i);
    check_pose(drive.pose, forward[700 - static_cast<std::size_t>(i)], 1e-6);  // mirrored time
  }
  drive.run(2.0);
  SequenceStatus s = player.status();
  CHECK(s.mode == SequenceMode::Waiting);
  CHECK(s.phase == 1);
  CHECK(s.keyframe == 0);
  check_pose(drive.pose, all(40));

  // Next resumes forward along the path.
  REQUIRE(player.gate(SequenceGate::Next).done);
  for (std::size_t i = 1; i <= 700; ++i) {
    drive.step(dt);
    check_pose(drive.pose, forward[i], 1e-6);
  }
}

TEST_CASE("sequence.back steps across into the phase before, not before the first keyframe",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer player(robot, lift_and_reach());
  Driver drive(player);
  const GateOutcome first = player.gate(SequenceGate::Back);
  CHECK_FALSE(first.done);
  CHECK(std::strcmp(first.why, "at the first keyframe: nothing to step back to") == 0);
  CHECK_FALSE(player.status().can_back);

  drive.run(1.0);
  REQUIRE(player.gate(SequenceGate::Next).done);
  drive.run(1.0);
  drive.run(0.2);  // on toward "reach" keyframe 1
  REQUIRE(player.gate(SequenceGate::Back).done);
  drive.run(3.0);
  check_pose(drive.pose, all(40));
  CHECK(player.status().can_back);
  REQUIRE(player.gate(SequenceGate::Back).done);  // back along the move into the phase
  drive.run(3.0);
  SequenceStatus s = player.status();
  CHECK(s.mode == SequenceMode::Waiting);
  CHECK(s.phase == 0);
  CHECK(s.keyframe == 1);
  check_pose(drive.pose, all(20));
  REQUIRE(player.gate(SequenceGate::Back).done);
  drive.run(3.0);
  check_pose(drive.pose, all(0));
  CHECK(player.status().keyframe == 0);
  CHECK_FALSE(player.gate(SequenceGate::Back).done);  // the very first keyframe

  // Forward again: through keyframe 1 to the gate at the end of "lift".
  REQUIRE(player.gate(SequenceGate::Next).done);
  drive.run(0.5);
  CHECK(player.status().mode == SequenceMode::Moving);  // resumed: on to the gate
  drive.run(2.0);
  CHECK(player.status().mode == SequenceMode::Waiting);
  check_pose(drive.pose, all(20));
}

TEST_CASE("sequence.back is refused into a gait phase and within one", "[sequence]") {
  const RobotModel robot = test_robot(4);
  const SequenceSpec spec = sequence({keyframe_phase("start", {key(all(0), 1)}),
                                      gait_phase("crawl", slow_wave(), GaitPhaseEnd::Time, 2.0),
                                      keyframe_phase("after", {key(all(10), 1, 5.0)})});
  SequencePlayer player(robot, spec);
  Driver drive(player);
  drive.run(0.5);  // moving into the gait
  GateOutcome back = player.gate(SequenceGate::Back);
  CHECK_FALSE(back.done);
  CHECK(std::strcmp(back.why, "a gait phase cannot be stepped back along") == 0);
  drive.run(4.0);  // in the keyframe phase after the gait, holding
  REQUIRE(player.status().phase == 2);
  CHECK(player.status().mode == SequenceMode::Holding);
  back = player.gate(SequenceGate::Back);
  CHECK_FALSE(back.done);
  CHECK(std::strcmp(back.why, "the phase before is a gait: back cannot retrace it") == 0);
  CHECK_FALSE(player.status().can_back);
}

TEST_CASE("sequence.pause freezes the output and the time, next is refused while paused",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SequencePlayer reference(robot, lift_and_reach());
  Driver ref(reference);
  SequencePlayer player(robot, lift_and_reach());
  Driver drive(player);
  drive.run(0.4);
  ref.run(0.4);
  REQUIRE(player.gate(SequenceGate::Pause).done);
  CHECK(player.status().mode == SequenceMode::Paused);
  const std::vector<double> frozen = drive.pose;
  const double t = player.time_s();
  drive.run(5.0, 0.01);
  check_pose(drive.pose, frozen, 0.0);
  CHECK(player.time_s() == t);
  const GateOutcome next = player.gate(SequenceGate::Next);
  CHECK_FALSE(next.done);
  CHECK(std::strcmp(next.why, "paused: sequence.pause resumes") == 0);

  REQUIRE(player.gate(SequenceGate::Pause).done);  // resume where it stopped
  CHECK(player.status().mode == SequenceMode::Moving);
  drive.run(0.3);
  ref.run(0.3);
  check_pose(drive.pose, ref.pose, 1e-9);

  // Back while paused: allowed, the sequence retreats.
  REQUIRE(player.gate(SequenceGate::Pause).done);
  REQUIRE(player.gate(SequenceGate::Back).done);
  CHECK(player.status().mode == SequenceMode::Backing);
  drive.run(3.0);
  check_pose(drive.pose, all(0));
  CHECK(player.status().mode == SequenceMode::Waiting);
}

TEST_CASE("A one-shot sequence ends Done on its last pose, a looping one starts again",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  SECTION("one-shot") {
    SequencePlayer player(
        robot,
        sequence({keyframe_phase("a", {key(all(0), 1), key(all(30), 1)}, Interpolation::Linear)}));
    Driver drive(player);
    drive.run(0.5);
    CHECK(player.status().progress == Approx(0.5));
    drive.run(2.0);
    CHECK(player.finished());
    const SequenceStatus s = player.status();
    CHECK(s.mode == SequenceMode::Done);
    CHECK(s.progress == 1.0);
    check_pose(drive.pose, all(30));
    CHECK_FALSE(player.gate(SequenceGate::Next).done);
    CHECK_FALSE(player.gate(SequenceGate::Back).done);
    player.restart();
    CHECK_FALSE(player.finished());
    drive.step(0.0);
    check_pose(drive.pose, all(0));
  }
  SECTION("loop: back to the first keyframe in its move_s, stretched as the joints need") {
    const SequenceSpec spec = sequence(
        {keyframe_phase("a", {key(all(0), 2), key(all(30), 1)}, Interpolation::Linear)}, true);
    SequencePlayer player(robot, spec);
    Driver drive(player);
    drive.run(2.0);
    check_pose(drive.pose, all(15));  // halfway back: the loop's move takes keyframe 0's 2 s
    drive.run(1.0);
    check_pose(drive.pose, all(0));
    CHECK_FALSE(player.finished());
    CHECK(player.status().phase == 0);
    drive.run(0.5);
    check_pose(drive.pose, all(15));

    const SequenceSpec fast = sequence(
        {keyframe_phase("a", {key(all(0), 0.01), key(all(90), 1)}, Interpolation::Linear)}, true);
    const SequencePreflight report = preflight_sequence(fast, robot);
    REQUIRE(report.stretched.size() == 1);
    CHECK(report.stretched[0].keyframe == 0);
    CHECK(report.stretched[0].needed_s == Approx(90.0 / (0.95 * 240.0)));
    SequencePlayer looping(robot, fast);
    Driver run(looping);
    run.run(1.0);
    CHECK(run.peak_speed(1.0) <= 0.95 * 240.0 * (1 + 1e-6));
  }
}

TEST_CASE("A keyframe phase without keyframes (the loader refuses them) ends the sequence",
          "[sequence]") {
  const RobotModel robot = test_robot(4);
  for (const bool first : {true, false}) {
    INFO((first ? "first phase empty" : "second phase empty"));
    std::vector<SequencePhase> phases{keyframe_phase("a", {key(all(10), 1)})};
    phases.insert(first ? phases.begin() : phases.end(), keyframe_phase("empty", {}));
    SequencePlayer player(robot, sequence(phases, true));
    Driver drive(player);
    drive.run(3.0, 0.01);
    CHECK(player.finished());
    for (double a : drive.pose) CHECK(std::isfinite(a));
    CHECK_FALSE(player.gate(SequenceGate::Back).done);
    CHECK(player.status().keyframe_count == 0);
  }
}
