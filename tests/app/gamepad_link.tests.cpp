// The console's gamepad link on simulated servos with the shipped default keymap's [gamepad]
// part: where each kind of command goes (the stop flag, the loop's Gamepad queue, the console),
// and that the pad's deadman drives and stops the real loop. No SDL: samples are made by hand.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "../control/control_fixtures.hpp"
#include "gamepad_link.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;

namespace {

struct LinkRig {
  RobotModel model = test::small_robot(8);
  SimBus bus{model};
  ControlLoop loop{model, {test::sine_gait("sidewinding", 20.0)}, bus};
  Keymap keymap;
  std::unique_ptr<app::GamepadLink> link;
  PadState pad;
  double t = 0.0;

  LinkRig() {
    Loaded<Keymap> k = load_keymap_file(std::string(SNAKE_SOURCE_DIR) + "/keymaps/default.toml");
    REQUIRE(k.ok());
    keymap = *k.value;
    REQUIRE(keymap.gamepad.present);
    link = std::make_unique<app::GamepadLink>(loop, keymap.gamepad);
    loop.start(t);
    pad.instance_id = 7;
    pad.name = "Xbox Wireless Controller";
    pad.mapped = true;
    step();  // the pad is seen with nothing pressed: a button held when it appears does not count
  }
  void set(PadButton b, bool down) { pad.buttons[static_cast<std::size_t>(b)] = down; }
  /// One poll, then one control tick.
  void step(int n = 1) {
    for (int i = 0; i < n; ++i) {
      link->on_sample(std::span<const PadState>(&pad, 1), t);
      t += 0.01;
      loop.tick(t, 0.01);
    }
  }
};

}  // namespace

TEST_CASE("The gamepad link drives the loop with the default layout: deadman, start, release",
          "[app][gamepad]") {
  LinkRig rig;
  rig.set(PadButton::LeftShoulder, true);  // the deadman: the first pad to press it leads
  rig.step();
  rig.set(PadButton::Y, true);  // Y arms
  rig.step(2);
  rig.set(PadButton::Y, false);
  rig.step();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  rig.set(PadButton::A, true);  // start, deadman held
  rig.step(2);
  REQUIRE(rig.loop.state() == MotionState::Running);
  rig.set(PadButton::A, false);
  rig.step(100);  // a second with the deadman held: still running
  CHECK(rig.loop.state() == MotionState::Running);
  rig.set(PadButton::LeftShoulder, false);  // let go
  rig.step();
  CHECK(rig.loop.state() != MotionState::Running);
}

TEST_CASE("The pad's stop button stops through the stop flag, without the deadman",
          "[app][gamepad]") {
  LinkRig rig;
  rig.set(PadButton::B, true);
  rig.step();
  CHECK(rig.loop.state() == MotionState::EStop);
}

TEST_CASE("The pad's console actions go to the console, with the pad's status", "[app][gamepad]") {
  LinkRig rig;
  rig.set(PadButton::LeftShoulder, true);  // the pad leads
  rig.step();
  rig.set(PadButton::Start, true);  // the tester
  rig.step();
  std::vector<Command> to_console;
  GamepadStatus status;
  REQUIRE(rig.link->external().take(to_console, status));
  REQUIRE(to_console.size() == 1);
  CHECK(to_console[0].action == ActionId::UiInputTester);
  CHECK(status.enabled);
  REQUIRE(status.pads.size() == 1);
  CHECK(status.pads[0].name == "Xbox Wireless Controller");
}
