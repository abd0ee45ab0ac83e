// The gamepad mapper driving the real control loop on simulated servos, tick by tick in virtual
// time: the deadman's renewals keep the gait running, its release and a disconnect stop it (the
// ticks recorded), a stop from elsewhere is never undone by the pad.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "loop_rig.hpp"
#include "snake/input/gamepad_mapper.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

PadInput button(PadButton b) {
  return {PadInput::Kind::Button, static_cast<int>(b)};
}

GamepadMapping layout() {
  GamepadMapping m;
  m.present = true;
  m.deadman = button(PadButton::LeftShoulder);
  PadButtonBinding start;
  start.input = button(PadButton::A);
  start.command.action = ActionId::MotionStart;
  m.buttons.push_back(start);
  return m;
}

/// The loop at 100 Hz with a pad polled before each tick, its commands submitted as the console
/// does (CommandSource::Gamepad), the loop's state fed back to the mapper.
struct PadRig : test::LoopRig {
  GamepadMapper mapper{layout()};
  PadState pad;
  bool connected = true;
  bool feedback = true;

  PadRig() : LoopRig(test::small_robot(8), {test::sine_gait("sidewinding", 20.0)}) {
    pad.instance_id = 3;
    pad.mapped = true;
    send(command(ActionId::MotionArm));
    tick();
    REQUIRE(loop.state() == MotionState::Armed);
  }

  void set(PadButton b, bool down) { pad.buttons[static_cast<std::size_t>(b)] = down; }

  /// One poll of the pad, then one tick.
  void step() {
    std::vector<PadState> pads;
    if (connected) pads.push_back(pad);
    std::vector<Command> out;
    if (feedback) mapper.observe_motion(loop.state());
    mapper.update(pads, t, out);
    for (const Command& c : out) REQUIRE(loop.submit(CommandSource::Gamepad, c));
    tick();
  }

  /// Deadman pressed, then start: Running.
  void drive() {
    step();
    set(PadButton::LeftShoulder, true);
    step();
    set(PadButton::A, true);
    step();
    REQUIRE(loop.state() == MotionState::Running);
    REQUIRE(loop.last_snapshot().lease_required);
  }

  /// Steps until the loop is no longer Running (at most `limit`); how many it took.
  int steps_until_not_running(int limit = 200) {
    int n = 0;
    while (loop.state() == MotionState::Running && n < limit) {
      step();
      ++n;
    }
    return n;
  }
};

}  // namespace

TEST_CASE("Held, the deadman keeps a pad-started gait running for as long as it is held",
          "[control][gamepad]") {
  PadRig rig;
  rig.drive();
  for (int i = 0; i < 500; ++i) {  // 5 s, far past every lease
    rig.step();
    REQUIRE(rig.loop.state() == MotionState::Running);
  }
}

TEST_CASE("Releasing the deadman stops the gait at once, within the lease", "[control][gamepad]") {
  PadRig rig;
  rig.drive();
  for (int i = 0; i < 100; ++i) rig.step();
  rig.set(PadButton::LeftShoulder, false);
  const double released_at = rig.t;
  const int ticks = rig.steps_until_not_running();
  CHECK(ticks == 1);  // the release reaches the very next tick
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK(rig.t - released_at <= LoopConfig{}.input_lease_s);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("released"));
  // A fresh deadman press alone does not restart it.
  rig.set(PadButton::LeftShoulder, true);
  for (int i = 0; i < 100; ++i) {
    rig.step();
    REQUIRE(rig.loop.state() != MotionState::Running);
  }
}

TEST_CASE("A disconnect while moving stops the gait within 200 ms", "[control][gamepad]") {
  PadRig rig;
  rig.drive();
  for (int i = 0; i < 100; ++i) rig.step();
  rig.connected = false;
  const double gone_at = rig.t;
  rig.steps_until_not_running();
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK(rig.t - gone_at <= 0.2);
  CHECK(rig.mapper.status().warning == "pad disconnected: gait stopping");
  // The stop ramp then brings it to rest; the gait's clock stands still from then on.
  for (int i = 0; i < 50 && rig.loop.state() == MotionState::Stopping; ++i) rig.step();
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.t - gone_at <= 0.2 + LoopConfig{}.stop_ramp_s + 2 * test::LoopRig::kPeriod);

  // Back with the deadman (and start) held: nothing moves until a fresh press.
  rig.connected = true;
  rig.pad.instance_id = 4;
  for (int i = 0; i < 100; ++i) {
    rig.step();
    REQUIRE(rig.loop.state() == MotionState::Armed);
  }
  rig.set(PadButton::LeftShoulder, false);
  rig.set(PadButton::A, false);
  rig.drive();
}

TEST_CASE("A pad that stops reporting lets the lease lapse", "[control][gamepad]") {
  // The gamepad thread hangs: no more updates, no release. The lease stops the gait.
  PadRig rig;
  rig.drive();
  for (int i = 0; i < 100; ++i) rig.step();
  const double last_poll = rig.t;
  while (rig.loop.state() == MotionState::Running && rig.t < last_poll + 2.0) rig.tick();
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK(rig.t - last_poll <= LoopConfig{}.input_lease_s + 2 * test::LoopRig::kPeriod);
}

TEST_CASE("The keyboard's stop is not undone by the pad's held deadman", "[control][gamepad]") {
  PadRig rig;
  rig.drive();
  for (int i = 0; i < 50; ++i) rig.step();
  rig.send(command(ActionId::MotionStop));  // the keyboard, while the pad's deadman stays held
  rig.step();
  REQUIRE(rig.loop.state() == MotionState::Stopping);
  for (int i = 0; i < 100; ++i) {
    rig.step();
    REQUIRE(rig.loop.state() != MotionState::Running);
  }
}
