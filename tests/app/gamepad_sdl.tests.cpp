// The whole gamepad path on a virtual SDL pad: SDL's poll thread -> the mapper -> the control
// loop on simulated servos, ticked here. Real time (SDL polls on its own thread): generous
// margins, never a tight deadline.
#include <catch2/catch.hpp>

#include <chrono>
#include <string>
#include <thread>

#include "../control/control_fixtures.hpp"
#include "../gamepad/virtual_pad.hpp"
#include "gamepad_link.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using namespace std::chrono_literals;

namespace {

struct SdlRig {
  RobotModel model = test::small_robot(8);
  SimBus bus{model};
  ControlLoop loop{model, {test::sine_gait("sidewinding", 20.0)}, bus};
  Keymap keymap;
  std::unique_ptr<app::GamepadLink> link;
  double t = 0.0;

  SdlRig() {
    Loaded<Keymap> k = load_keymap_file(std::string(SNAKE_SOURCE_DIR) + "/keymaps/default.toml");
    REQUIRE(k.ok());
    keymap = *k.value;
    loop.start(t);
    std::vector<std::string> warnings;
    std::string error;
    link = app::GamepadLink::start(loop, keymap.gamepad, GamepadOptions{}, warnings, error);
    REQUIRE(link != nullptr);
  }
  ~SdlRig() { link.reset(); }
  /// Ticks the loop in real time for `d` (at 100 Hz).
  void run_for(std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      t += 0.01;
      loop.tick(t, 0.01);
      std::this_thread::sleep_for(10ms);
    }
  }
  /// Ticks until `done` or `limit` passes; whether it happened.
  template <typename F>
  bool run_until(F done, std::chrono::milliseconds limit = 3000ms) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (!done() && std::chrono::steady_clock::now() < end) run_for(10ms);
    return done();
  }
};

}  // namespace

TEST_CASE("A virtual SDL pad arms, drives with its deadman, and stops when let go or unplugged",
          "[app][gamepad][realtime]") {
  SdlRig rig;
  test::VirtualPad pad(test::xbox_desc("Virtual Xbox pad"));
  const int kA = pad.joystick_button_for(SDL_CONTROLLER_BUTTON_A);
  const int kY = pad.joystick_button_for(SDL_CONTROLLER_BUTTON_Y);
  const int kLeftShoulder = pad.joystick_button_for(SDL_CONTROLLER_BUTTON_LEFTSHOULDER);
  REQUIRE(kA >= 0);
  REQUIRE(kY >= 0);
  REQUIRE(kLeftShoulder >= 0);
  rig.run_for(100ms);  // seen with nothing pressed
  pad.button(kLeftShoulder, true);
  rig.run_for(100ms);
  pad.button(kY, true);
  REQUIRE(rig.run_until([&] { return rig.loop.state() == MotionState::Armed; }));
  pad.button(kY, false);
  pad.button(kA, true);
  REQUIRE(rig.run_until([&] { return rig.loop.state() == MotionState::Running; }));
  pad.button(kA, false);
  rig.run_for(500ms);  // the held deadman keeps it going
  CHECK(rig.loop.state() == MotionState::Running);
  pad.button(kLeftShoulder, false);
  CHECK(rig.run_until([&] { return rig.loop.state() != MotionState::Running; }, 1000ms));

  // Again, then the pad is unplugged while the gait runs.
  REQUIRE(rig.run_until([&] { return rig.loop.state() == MotionState::Armed; }));
  pad.button(kLeftShoulder, true);
  rig.run_for(100ms);
  pad.button(kA, true);
  REQUIRE(rig.run_until([&] { return rig.loop.state() == MotionState::Running; }));
  pad.detach();
  CHECK(rig.run_until([&] { return rig.loop.state() != MotionState::Running; }, 1000ms));
}

TEST_CASE("The pad's stop button stops the loop and the pad rumbles", "[app][gamepad][realtime]") {
  SdlRig rig;
  test::FeedbackLog feedback;
  SDL_VirtualJoystickDesc desc = test::xbox_desc("Virtual rumble pad");
  desc.userdata = &feedback;
  desc.Rumble = test::record_rumble;
  test::VirtualPad pad(desc);
  const int kB = pad.joystick_button_for(SDL_CONTROLLER_BUTTON_B);
  REQUIRE(kB >= 0);
  rig.run_for(100ms);  // seen with nothing pressed
  pad.button(kB, true);
  REQUIRE(rig.run_until([&] { return rig.loop.state() == MotionState::EStop; }));
  CHECK(rig.run_until([&] { return feedback.rumbles.load() > 0; }, 1000ms));
}
