// A start on servos already holding a pose with torque on (a previous run ended with --end hold,
// the robot wrapped around a pole): the console keeps them holding and says so, never drops them
// and never claims them limp. Simulated servos behind the real Dynamixel code, virtual time.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "control_fixtures.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

namespace xs = dxl2::xseries;

void write_byte(sim::SimulatedServo& s, dxl2::ControlItem item, std::uint8_t value) {
  REQUIRE(s.write(item.address, std::span<const std::uint8_t>(&value, 1)) == 0);
}

/// Servos some of which hold with torque on before the console starts; the loop is started by
/// start(), after the test has set them up.
struct HoldRig {
  explicit HoldRig(int modules = 8)
      : model(test::small_robot(modules)),
        bus(model),
        loop(model, {test::sine_gait("sidewinding", 20.0)}, bus) {
    loop.enable_event_queue();
  }

  sim::SimulatedServo& servo(int id) { return *bus.chain().servo(static_cast<std::uint8_t>(id)); }
  void hold(int id) { write_byte(servo(id), xs::kTorqueEnable, 1); }
  void hold_all() {
    for (int id = 1; id <= static_cast<int>(model.module_count()); ++id) hold(id);
  }
  std::vector<std::int32_t> servo_goals() {
    std::vector<std::int32_t> out;
    for (int id = 1; id <= static_cast<int>(model.module_count()); ++id) {
      out.push_back(servo(id).goal_position_ticks());
    }
    return out;
  }
  std::vector<bool> servo_torque() {
    std::vector<bool> out;
    for (int id = 1; id <= static_cast<int>(model.module_count()); ++id) {
      out.push_back(servo(id).torque_enabled());
    }
    return out;
  }
  void start() {
    loop.start(t);
    collect();
  }
  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      t += 0.01;
      loop.tick(t, 0.01);
    }
    collect();
  }
  void send(const Command& c) { REQUIRE(loop.submit(c)); }
  void collect() {
    while (const std::optional<ControlEvent> e = loop.pop_event()) {
      log += std::string(e->text_view()) + "\n";
      if (e->kind == EventKind::Warning) warnings += std::string(e->text_view()) + "\n";
    }
  }
  std::vector<std::uint8_t> torque_expected() const {
    const auto expected = loop.core().torque_expected();
    return {expected.begin(), expected.end()};
  }

  RobotModel model;
  SimBus bus;
  ControlLoop loop;
  double t = 0.0;
  std::string log;
  std::string warnings;
};

}  // namespace

TEST_CASE("Servos all found holding stay holding: Armed, their own goals, nothing moves",
          "[control][holding]") {
  HoldRig rig;
  rig.hold_all();
  const std::vector<std::int32_t> goals = rig.servo_goals();
  rig.start();
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK_THAT(rig.log, Contains("found holding with torque on (a previous run ended with --end "
                               "hold): holding the present pose; motion.disarm lets go"));
  CHECK_THAT(rig.log, !Contains("observing only"));
  CHECK(rig.servo_torque() == std::vector<bool>(8, true));
  CHECK(rig.torque_expected() == std::vector<std::uint8_t>(8, 1));
  rig.tick(200);
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.servo_torque() == std::vector<bool>(8, true));
  CHECK(rig.servo_goals() == goals);  // not a tick of sag, no gait started
  for (std::size_t n = 0; n < 8; ++n) {
    CHECK(rig.loop.goal_deg()[n] ==
          Approx(rig.model.servo_to_joint_deg(n, xunits::ticks_to_deg(goals[n]))).margin(1e-9));
  }
  // Armed: the Bus Watchdog is set as arming sets it (0.26 s = 13 units of 20 ms).
  CHECK(rig.servo(1).control_table()[xs::kBusWatchdog.address] == 13);
}

TEST_CASE("A servo found holding off its goal keeps its own goal, not where it stands",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold_all();
  const std::int32_t goal = rig.servo(2).goal_position_ticks();
  const std::uint8_t slow[4] = {1, 0, 0, 0};
  REQUIRE(rig.servo(2).write(xs::kProfileAcceleration.address, slow) == 0);
  REQUIRE(rig.servo(2).write(xs::kProfileVelocity.address, slow) == 0);
  rig.servo(2).set_present_position(goal + 300);  // a load pushed it; it is pulling back
  rig.start();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  rig.tick(200);
  CHECK(rig.servo(2).goal_position_ticks() == goal);
  CHECK(rig.servo(2).torque_enabled());
}

TEST_CASE("Disarming a robot found holding lets go of every servo, arming holds again",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold_all();
  rig.start();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  rig.send(command(ActionId::MotionDisarm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK(rig.servo_torque() == std::vector<bool>(4, false));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.servo_torque() == std::vector<bool>(4, true));
}

TEST_CASE("A gait starts on a robot found holding only when the operator starts it",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold_all();
  rig.start();
  rig.tick(50);
  CHECK(rig.loop.state() == MotionState::Armed);
  rig.send(command(ActionId::MotionStart));
  rig.tick(100);
  CHECK(rig.loop.state() == MotionState::Running);
}

TEST_CASE("Some servos found holding: Disarmed, their torque kept and shown, a warning names them",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold(1);
  rig.hold(3);
  const std::vector<std::int32_t> goals = rig.servo_goals();
  rig.start();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK(rig.torque_expected() == std::vector<std::uint8_t>{1, 0, 1, 0});
  CHECK_THAT(rig.warnings, Contains("servo ids 1, 3 found holding with torque on"));
  rig.tick(200);
  CHECK(rig.servo_torque() == std::vector<bool>{true, false, true, false});
  CHECK(rig.servo_goals()[0] == goals[0]);
  CHECK(rig.servo_goals()[2] == goals[2]);
  CHECK(rig.torque_expected() == std::vector<std::uint8_t>{1, 0, 1, 0});
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.servo_torque() == std::vector<bool>(4, true));
  rig.send(command(ActionId::MotionDisarm));
  rig.tick();
  CHECK(rig.servo_torque() == std::vector<bool>(4, false));
}

TEST_CASE("Servos found holding with a finding that blocks arming stay holding, Disarmed",
          "[control][holding]") {
  HoldRig rig(4);
  write_byte(rig.servo(3), xs::kOperatingMode, 4);
  rig.hold_all();
  rig.start();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK_THAT(rig.log, Contains("servo id 3 is holding with torque on and needs Operating Mode = "
                               "position: disarm first (A), then restart"));
  CHECK(rig.torque_expected() == std::vector<std::uint8_t>(4, 1));
  rig.tick(100);
  CHECK(rig.servo_torque() == std::vector<bool>(4, true));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK_THAT(rig.warnings, Contains("cannot arm"));
  rig.send(command(ActionId::MotionDisarm));
  rig.tick();
  CHECK(rig.servo_torque() == std::vector<bool>(4, false));
}

TEST_CASE("The supervisor watches servos found holding: a silent one is a fault",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold_all();
  rig.start();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  rig.bus.chain().faults().silent_ids.push_back(2);
  rig.tick(30);
  CHECK(rig.loop.state() == MotionState::Fault);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("no feedback from servo id 2"));
}

TEST_CASE("A Bus Watchdog that tripped before the start is cleared when the loop holds",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold_all();
  // 20 ms, left set by a console that died: it trips in the scan's quiet broadcast window (the
  // servo stops where it is, torque on) and then refuses every goal until it is written 0.
  write_byte(rig.servo(1), xs::kBusWatchdog, 1);
  rig.start();
  INFO(rig.log);
  REQUIRE(rig.loop.state() == MotionState::Armed);
  REQUIRE(rig.servo(1).control_table()[xs::kBusWatchdog.address] == 255);
  rig.tick();
  CHECK(rig.servo(1).control_table()[xs::kBusWatchdog.address] == 13);
  // Goals reach the servo again: a gait moves it.
  rig.send(command(ActionId::MotionStart));
  rig.tick(100);
  const std::int32_t before = rig.servo(1).goal_position_ticks();
  rig.tick(20);
  CHECK(rig.servo(1).goal_position_ticks() != before);
}

TEST_CASE("An arming that fails does not drop the servos that were holding before it",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold(1);
  rig.hold(3);
  rig.start();
  rig.tick(10);
  REQUIRE(rig.loop.state() == MotionState::Disarmed);
  // Servo 2 falls silent just now: one lost reply does not refuse arming, but set_torque(true)
  // finds no fresh position for it and refuses.
  rig.bus.chain().faults().silent_ids.push_back(2);
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK_THAT(rig.warnings, Contains("cannot arm"));
  CHECK(rig.servo_torque() == std::vector<bool>{true, false, true, false});
  CHECK(rig.torque_expected() == std::vector<std::uint8_t>{1, 0, 1, 0});
}

TEST_CASE("Disarmed with some servos holding, one of them falling silent is warned, once",
          "[control][holding]") {
  HoldRig rig(4);
  rig.hold(1);
  rig.hold(3);
  rig.start();
  rig.tick(10);
  rig.bus.chain().faults().silent_ids.push_back(3);
  rig.bus.chain().faults().silent_ids.push_back(4);  // limp: its silence is only a stale row
  rig.tick(50);
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK_THAT(rig.warnings, Contains("servo id 3 (module 2) holds with torque on but has not "
                                    "answered for"));
  CHECK_THAT(rig.warnings, !Contains("servo id 4 (module 3) holds"));
  const std::string once = rig.warnings;
  rig.tick(50);
  CHECK(rig.warnings == once);
}

TEST_CASE("A servo found holding beyond its joint limits is not pulled back by the start",
          "[control][holding]") {
  HoldRig rig(4);
  // 100 degrees on a joint limited to +-90: holding there, arming would clamp (move) it.
  const auto beyond = static_cast<std::int32_t>(xunits::goal_ticks(100.0));
  const std::uint8_t goal[4] = {static_cast<std::uint8_t>(beyond & 0xFF),
                                static_cast<std::uint8_t>((beyond >> 8) & 0xFF), 0, 0};
  REQUIRE(rig.servo(2).write(xs::kGoalPosition.address, goal) == 0);
  rig.servo(2).set_present_position(beyond);
  rig.hold_all();
  rig.start();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK_THAT(rig.warnings, Contains("every servo found holding with torque on") &&
                               Contains("a servo holds beyond its joint limits"));
  rig.tick(100);
  CHECK(rig.servo(2).goal_position_ticks() == beyond);
  CHECK(rig.servo_torque() == std::vector<bool>(4, true));
}
