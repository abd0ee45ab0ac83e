// Keyframe sequences in the loop on simulated servos: the operator's gates, abort, the end of a
// one-shot sequence, jogging one joint, the teach-in slot. Virtual time.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "loop_rig.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/gait/sequence_spec.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

constexpr int kModules = 8;

Keyframe keyframe(const char* name, std::vector<double> angles, double move_s,
                  double hold_s = 0.0) {
  Keyframe k;
  k.name = name;
  for (double a : angles) k.angles_deg.push_back(Expression::constant(a));
  k.move_s = move_s;
  k.hold_s = hold_s;
  return k;
}

std::vector<double> all(double a) {
  return std::vector<double>(kModules, a);
}

/// Two keyframe phases: "bend" (straight, then every joint at 20 deg) with a gate at its end,
/// then "back" (to 10 deg); one-shot.
SequenceSpec two_phases(bool loop = false) {
  SequenceSpec s;
  s.name = "bend";
  s.module_count = kModules;
  s.transition_s = 0.2;
  s.loop = loop;
  SequencePhase first;
  first.name = "bend";
  first.wait = true;
  first.keyframes.push_back(keyframe("straight", all(0.0), 1.0));
  first.keyframes.push_back(keyframe("bent", all(20.0), 0.5));
  SequencePhase second;
  second.name = "ease";
  second.keyframes.push_back(keyframe("eased", all(10.0), 0.5));
  s.phases = {first, second};
  return s;
}

struct Rig : test::LoopRig {
  explicit Rig(std::vector<SequenceSpec> sequences = {two_phases()}, bool teach = false)
      : LoopRig(test::small_robot(kModules), {test::sine_gait("wave", 20.0)}, std::move(sequences),
                teach) {}
  void select(const char* name) {
    send(command(ActionId::GaitSelect, name));
    tick();
  }
  /// Ticks until `pred` or `limit` ticks; whether it held.
  template <class Pred>
  bool tick_until(Pred pred, int limit = 2000) {
    for (int i = 0; i < limit; ++i) {
      if (pred()) return true;
      tick();
    }
    return pred();
  }
  const SequenceStatus& status() const { return loop.last_snapshot().sequence; }
  /// How many of the newest events contain `text`.
  int count_logged(const std::string& text) const {
    int n = 0;
    for (const ControlEvent& e : loop.last_snapshot().events) {
      n += std::string(e.text.data()).find(text) != std::string::npos;
    }
    return n;
  }
  bool logged(const std::string& text) const { return count_logged(text) > 0; }
};

bool near_all(const std::vector<double>& v, double a, double tol = 0.05) {
  return std::all_of(v.begin(), v.end(), [&](double x) { return std::fabs(x - a) < tol; });
}

}  // namespace

TEST_CASE("A sequence is a motion source of the loop: listed after the gaits, named, kinded",
          "[control][sequence]") {
  Rig rig({two_phases()}, true);
  REQUIRE(rig.loop.source_count() == 3);
  CHECK(rig.loop.source_name(0) == "wave");
  CHECK(rig.loop.source_kind(0) == "gait");
  CHECK(rig.loop.source_name(1) == "bend");
  CHECK(rig.loop.source_kind(1) == "sequence");
  CHECK(rig.loop.source_name(2) == "teach-in");
  CHECK(rig.loop.teach_slot() == 2);
  CHECK(rig.loop.gait_index("bend") == 1);
  rig.select("bend");
  CHECK(rig.status().active);
  CHECK(rig.status().phase_count == 2);
  rig.select("wave");
  CHECK_FALSE(rig.status().active);
}

TEST_CASE("A sequence waits at its gate until sequence.next, then plays on and ends holding",
          "[control][sequence]") {
  Rig rig;
  rig.select("bend");
  rig.send(command(ActionId::SequenceNext));
  rig.tick();
  CHECK(rig.logged("sequence.next ignored: the sequence is not running"));
  rig.arm_and_start();
  REQUIRE(rig.tick_until([&] { return rig.status().mode == SequenceMode::Waiting; }));
  CHECK(rig.status().phase == 0);
  CHECK(rig.loop.state() == MotionState::Running);
  rig.tick();
  CHECK(rig.logged("bend: waiting for you at phase 1/2 bend (sequence.next)"));
  // Waiting holds the gate's pose: the operator's turn, nothing moves.
  rig.tick(50);
  CHECK(near_all(rig.goals(), 20.0));
  CHECK(rig.status().mode == SequenceMode::Waiting);
  rig.send(command(ActionId::SequenceNext));
  rig.tick();
  CHECK(rig.logged("sequence.next: moving"));
  CHECK(rig.logged("bend: phase 2/2 ease"));
  // The one-shot sequence plays its last phase, then the loop ramps to rest and holds.
  REQUIRE(rig.tick_until([&] { return rig.loop.state() == MotionState::Armed; }));
  CHECK(rig.logged("at rest: holding"));
  CHECK(near_all(rig.goals(), 10.0, 0.5));
  // The next start plays it again from its first keyframe.
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Running);
  CHECK(rig.status().phase == 0);
  CHECK(rig.status().mode != SequenceMode::Done);
}

TEST_CASE("The gates refuse what does not apply, saying why", "[control][sequence]") {
  Rig rig;
  rig.arm_and_start();  // the gait "wave" is selected
  rig.send(command(ActionId::SequenceNext));
  rig.tick();
  CHECK(rig.logged("sequence.next ignored: wave is not a sequence"));
  rig.send(command(ActionId::SequenceAbort));
  rig.tick();
  CHECK(rig.logged("sequence.abort ignored: wave is not a sequence"));
}

TEST_CASE("sequence.abort ramps to rest and holds, the next start begins the sequence again",
          "[control][sequence]") {
  Rig rig;
  rig.select("bend");
  rig.arm_and_start();
  rig.tick(30);  // moving toward "bent"
  REQUIRE(rig.status().mode == SequenceMode::Moving);
  rig.send(command(ActionId::SequenceAbort, "hold"));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Stopping);
  REQUIRE(rig.tick_until([&] { return rig.loop.state() == MotionState::Armed; }));
  const std::vector<double> held = rig.goals();
  rig.tick(50);
  CHECK(rig.goals() == held);
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  CHECK(rig.status().phase == 0);
  CHECK(rig.loop.last_snapshot().gait_time_s < 0.05);  // from its beginning
}

TEST_CASE("sequence.abort home takes the body to the straight pose from wherever it is",
          "[control][sequence]") {
  Rig rig;
  rig.select("bend");
  rig.arm_and_start();
  REQUIRE(rig.tick_until([&] { return rig.status().mode == SequenceMode::Waiting; }));
  rig.send(command(ActionId::SequenceAbort, "home"));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
  REQUIRE(rig.tick_until([&] { return near_all(rig.goals(), 0.0, 1e-9); }));
  CHECK(rig.logged("home: holding the straight pose"));
}

TEST_CASE("sequence.pause freezes a moving sequence, again resumes it", "[control][sequence]") {
  Rig rig;
  rig.select("bend");
  rig.arm_and_start();
  rig.tick(40);  // the blend in has finished; moving toward "bent"
  rig.send(command(ActionId::SequencePause));
  rig.tick(5);  // the goals catch up with the frozen target
  REQUIRE(rig.status().mode == SequenceMode::Paused);
  const std::vector<double> frozen = rig.goals();
  rig.tick(100);
  CHECK(rig.goals() == frozen);
  rig.send(command(ActionId::SequencePause));
  rig.tick(20);
  CHECK(rig.goals() != frozen);
}

TEST_CASE(
    "A sequence never asks the joints for more than the robot's speed: the limiter never cuts",
    "[control][sequence]") {
  SequenceSpec fast = two_phases();
  fast.phases[0].keyframes[1].move_s = 0.01;  // 20 deg in 10 ms: 2000 deg/s asked
  Rig rig({fast});
  rig.select("bend");
  rig.arm_and_start();
  std::size_t clamped_ticks = 0;
  std::string log;
  for (int i = 0; i < 400; ++i) {
    rig.tick();
    const std::vector<double> d = rig.desired();
    const std::vector<double> g = rig.goals();
    for (std::size_t n = 0; n < d.size(); ++n) {
      if (std::fabs(d[n] - g[n]) > 1e-6) {
        ++clamped_ticks;
        if (n == 0)
          log += "tick " + std::to_string(i) + ": desired " + std::to_string(d[n]) + ", goal " +
                 std::to_string(g[n]) + "\n";
      }
    }
  }
  CHECK(rig.status().stretched);
  // The loop blends into the sequence's first pose (0.2 s) while the sequence waits, then the
  // sequence plays: the goals follow the plan exactly (they used to overshoot to 21.5 deg as the
  // blend and the move added up).
  INFO(log);
  CHECK(clamped_ticks == 0);
}

TEST_CASE("servo.jog_up and jog_down turn one joint by the jog step while armed and holding",
          "[control][sequence]") {
  Rig rig;
  Command jog = command(ActionId::ServoJogUp);
  jog.servo_id = rig.model.modules[3].servo_id;
  rig.send(jog);
  rig.tick();
  CHECK(rig.logged("servo.jog_up ignored: arm first"));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  const std::vector<double> before = rig.goals();
  rig.send(jog);
  rig.send(jog);
  rig.tick(30);
  std::vector<double> after = rig.goals();
  CHECK(after[3] == Approx(before[3] + 4.0));
  after[3] = before[3];
  CHECK(after == before);  // nothing else moved
  Command down = jog;
  down.action = ActionId::ServoJogDown;
  rig.send(down);
  rig.tick(30);
  CHECK(rig.goals()[3] == Approx(before[3] + 2.0));
  // Not while a motion runs.
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  rig.send(jog);
  rig.tick();
  CHECK(rig.logged("servo.jog_up ignored: stop the motion first"));
}

TEST_CASE("Jogging stops at the joint's limit and says so", "[control][sequence]") {
  Rig rig;
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  Command jog = command(ActionId::ServoJogUp);
  jog.servo_id = rig.model.modules[0].servo_id;
  const double limit = rig.model.modules[0].max_deg;
  for (int i = 0; i < 60; ++i) rig.send(jog), rig.tick();
  rig.tick(200);
  CHECK(rig.goals()[0] == Approx(limit));
  CHECK(rig.logged("is at its limit"));
}

TEST_CASE("The teach-in slot plays what the console hands it, swapped in between ticks",
          "[control][sequence]") {
  Rig rig({}, true);
  SequenceSpec taught;
  taught.module_count = kModules;
  SequencePhase phase;
  phase.name = "taught";
  phase.keyframes.push_back(keyframe("a", all(0.0), 1.0));
  phase.keyframes.push_back(keyframe("b", all(-15.0), 1.0));
  taught.phases.push_back(phase);
  // Refused: wrong robot, no pose.
  SequenceSpec other = taught;
  other.module_count = 16;
  CHECK_THAT(rig.loop.load_teach_sequence(other), Contains("for 16 modules"));
  SequenceSpec empty;
  empty.module_count = kModules;
  CHECK_THAT(rig.loop.load_teach_sequence(empty), Contains("capture a pose first"));
  std::string why;
  std::thread console([&] { why = rig.loop.load_teach_sequence(taught); });
  console.join();
  CHECK(why.empty());
  rig.tick();
  CHECK(rig.logged("teach-in: the taught poses are loaded"));
  rig.select("teach-in");
  rig.arm_and_start();
  REQUIRE(rig.tick_until([&] { return rig.loop.state() == MotionState::Armed; }));
  CHECK(near_all(rig.goals(), -15.0, 0.5));
  // A new hand-over waits while the teach-in slot plays, and lands once it has stopped.
  rig.send(command(ActionId::MotionStart));
  rig.tick(10);
  REQUIRE(rig.loop.state() == MotionState::Running);
  taught.phases[0].keyframes[1] = keyframe("c", all(25.0), 1.0);
  CHECK(rig.loop.load_teach_sequence(taught).empty());
  rig.tick(5);
  CHECK(rig.count_logged("teach-in: the taught poses are loaded") == 1);
  rig.send(command(ActionId::MotionStop));
  REQUIRE(rig.tick_until([&] { return rig.loop.state() == MotionState::Armed; }));
  rig.tick();
  CHECK(rig.count_logged("teach-in: the taught poses are loaded") == 2);
  rig.send(command(ActionId::MotionStart));
  REQUIRE(rig.tick_until([&] { return rig.status().mode == SequenceMode::Done; }));
  rig.tick(100);
  CHECK(near_all(rig.goals(), 25.0, 0.5));
}

TEST_CASE("gait.next and gait.prev step within the kind selected: gaits, or sequences",
          "[control][sequence]") {
  SequenceSpec other = two_phases();
  other.name = "other";
  test::LoopRig rig(test::small_robot(kModules),
                    {test::sine_gait("one", 10.0), test::sine_gait("two", 10.0)},
                    {two_phases(), other}, true);
  const auto selected = [&] { return rig.loop.source_name(rig.loop.last_snapshot().gait); };
  rig.send(command(ActionId::GaitSelect, "two"));
  rig.tick();
  rig.send(command(ActionId::GaitNext));
  rig.tick();
  CHECK(selected() == "one");  // wrapped among the gaits, not on to a sequence
  rig.send(command(ActionId::GaitPrev));
  rig.tick();
  CHECK(selected() == "two");
  rig.send(command(ActionId::GaitSelect, "other"));
  rig.tick();
  rig.send(command(ActionId::GaitNext));
  rig.tick();
  CHECK(selected() == "teach-in");
  rig.send(command(ActionId::GaitNext));
  rig.tick();
  CHECK(selected() == "bend");
}
