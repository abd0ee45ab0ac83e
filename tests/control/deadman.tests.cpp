// The keyboard deadman: a held motion.start runs the gait while the key is held, at the repeat
// settings keyboards ship with (delay 250-660 ms before auto-repeat, 20-40 Hz), and stops when it
// is let go. Virtual time: the key's press, repeats and release are commands due at given times.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "loop_rig.hpp"
#include "snake/control/control_loop.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

struct Rig : test::LoopRig {
  Rig() : LoopRig(test::small_robot(8), {test::sine_gait("sidewinding", 20.0)}) {
    loop.enable_event_queue();
  }
};

/// One key event, due at `at_s` of the rig's clock.
struct KeyEvent {
  double at_s = 0.0;
  bool release = false;
};

Command held_start(bool released = false) {
  Command c = command(ActionId::MotionStart, {}, 0.0, /*held=*/true);
  c.released = released;
  return c;
}

/// A key pressed at `press_s`, repeating after `delay_s` every `interval_s` until `end_s`.
std::vector<KeyEvent> hold(double press_s, double delay_s, double interval_s, double end_s) {
  std::vector<KeyEvent> keys{{press_s, false}};
  for (double t = press_s + delay_s; t <= end_s + 1e-9; t += interval_s) keys.push_back({t, false});
  return keys;
}

/// What happened while the key events were played into the loop, tick by tick.
struct Played {
  int ticks_not_running = 0;  ///< ticks between the press and the last event not Running
  std::vector<std::string> stopping_events;  ///< "stopping: ..." lines up to the last event
  double last_event_s = 0.0;
};

Played play(Rig& rig, const std::vector<KeyEvent>& keys) {
  Played p;
  p.last_event_s = keys.back().at_s;
  std::size_t next = 0;
  bool pressed = false;
  while (next < keys.size()) {
    const double tick_at = rig.t + Rig::kPeriod;
    // A key event reaches the loop's queue before the tick that follows it.
    while (next < keys.size() && keys[next].at_s <= tick_at - 1e-9) {
      rig.send(held_start(keys[next].release));
      pressed = true;
      ++next;
    }
    rig.tick();
    if (pressed && next < keys.size() && rig.loop.state() != MotionState::Running) {
      ++p.ticks_not_running;
    }
    while (const std::optional<ControlEvent> e = rig.loop.pop_event()) {
      if (e->text_view().find("stopping") != std::string_view::npos) {
        p.stopping_events.emplace_back(e->text_view());
      }
    }
  }
  return p;
}

/// Ticks from now until the loop leaves Running (at most `limit`).
int ticks_until_not_running(Rig& rig, int limit = 200) {
  int n = 0;
  while (rig.loop.state() == MotionState::Running && n < limit) {
    rig.tick();
    ++n;
  }
  return n;
}

void arm(Rig& rig) {
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  while (rig.loop.pop_event()) {
  }
}

}  // namespace

TEST_CASE("Holding w runs continuously at common keyboard repeat settings", "[control][deadman]") {
  struct Setting {
    double delay_s, rate_hz;
  };
  // The X11/Wayland default (500 ms, 25 Hz, here 40 ms), the slowest delay a desktop offers at
  // 20 Hz, the quickest at 40 Hz.
  const Setting setting = GENERATE(Setting{0.5, 25.0}, Setting{0.66, 20.0}, Setting{0.25, 40.0});
  INFO("repeat delay " << setting.delay_s << " s, rate " << setting.rate_hz << " Hz");
  Rig rig;
  arm(rig);
  const double press = rig.t;
  const Played p = play(rig, hold(press, setting.delay_s, 1.0 / setting.rate_hz, press + 3.0));
  CHECK(p.ticks_not_running == 0);
  CHECK(p.stopping_events.empty());
  for (const std::string& line : p.stopping_events) INFO(line);
  REQUIRE(rig.loop.state() == MotionState::Running);
  // Let go: it stops within the (normal) lease of the last repeat, not the first lease (a tick
  // for the repeat to be taken, a tick for the lease to be seen over).
  const int after = ticks_until_not_running(rig);
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK(rig.t - p.last_event_s <= LoopConfig{}.input_lease_s + 2 * Rig::kPeriod + 1e-9);
  CHECK(after >= 1);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("input lease expired"));
}

TEST_CASE("A single press without repeats runs for the first lease, then stops",
          "[control][deadman]") {
  Rig rig;
  arm(rig);
  const double press = rig.t;
  play(rig, {{press, false}});
  REQUIRE(rig.loop.state() == MotionState::Running);
  ticks_until_not_running(rig);
  CHECK(rig.loop.state() == MotionState::Stopping);
  const double lasted = rig.t - press;
  CHECK(lasted >= LoopConfig{}.input_first_lease_s - 1e-9);
  CHECK(lasted <= LoopConfig{}.input_first_lease_s + 2 * Rig::kPeriod + 1e-9);
}

TEST_CASE("After the lease lapsed the next press gets a first lease again", "[control][deadman]") {
  Rig rig;
  arm(rig);
  play(rig, hold(rig.t, 0.5, 0.04, rig.t + 1.0));
  ticks_until_not_running(rig);
  REQUIRE(rig.loop.state() == MotionState::Stopping);
  rig.tick(5);
  while (rig.loop.pop_event()) {
  }
  // Pressed again while the gait ramps down: the auto-repeat delay starts over.
  const double press = rig.t;
  const Played p = play(rig, hold(press, 0.5, 0.04, press + 1.5));
  CHECK(p.ticks_not_running == 0);
  CHECK(p.stopping_events.empty());
  CHECK(rig.loop.state() == MotionState::Running);
}

TEST_CASE("A key release ends held motion within one tick", "[control][deadman]") {
  Rig rig;
  arm(rig);
  const double press = rig.t;
  SECTION("after the repeats began") {
    std::vector<KeyEvent> keys = hold(press, 0.5, 0.04, press + 1.0);
    keys.push_back({press + 1.02, true});
    play(rig, keys);
  }
  SECTION("before the first repeat") {
    play(rig, {{press, false}, {press + 0.2, true}});
  }
  // The tick that took the release began the stop.
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("released"));
  rig.tick(30);
  CHECK(rig.loop.state() == MotionState::Armed);
}

TEST_CASE("A release does not stop a gait started by a toggle", "[control][deadman]") {
  Rig rig;
  arm(rig);
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Running);
  rig.send(held_start(/*released=*/true));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Running);
  rig.tick(100);
  CHECK(rig.loop.state() == MotionState::Running);
}

TEST_CASE("The input leases are checked finite and in range", "[control][deadman]") {
  const RobotModel robot = test::small_robot(4);
  SimBus bus(robot);
  for (double bad : {std::nan(""), HUGE_VAL, 0.0, -0.3, 0.01, 60.0}) {
    INFO(bad);
    LoopConfig first;
    first.input_first_lease_s = bad;
    CHECK_THROWS_WITH(ControlLoop(robot, {}, bus, first), Contains("input_first_lease_s"));
    LoopConfig lease;
    lease.input_lease_s = bad;
    CHECK_THROWS_WITH(ControlLoop(robot, {}, bus, lease), Contains("input_lease_s"));
  }
  CHECK(loop_config_problem(LoopConfig{}).empty());
}
