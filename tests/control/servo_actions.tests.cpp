// The operator's one-servo actions through the loop on simulated servos: servo.ping, servo.led
// and servo.inspect observe at any time; servo.torque switches one servo only while nothing
// runs, and the state, torque_expected and the servos agree afterwards. Virtual time.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "loop_rig.hpp"
#include "snake/control/control_loop.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using snake::test::command;

namespace {

struct Rig : test::LoopRig {
  Rig() : LoopRig(test::small_robot(8), {test::sine_gait("sidewinding", 20.0)}) {
    loop.enable_event_queue();
  }
  /// Every event since the last call, one per line.
  std::string said() {
    std::string all;
    while (const std::optional<ControlEvent> e = loop.pop_event()) {
      all.append(event_kind_name(e->kind)).append(": ").append(e->text_view()).append("\n");
    }
    return all;
  }
  void act(ActionId id, int servo_id) {
    Command c = command(id);
    c.servo_id = servo_id;
    send(c);
    tick();
  }
  void arm() {
    send(command(ActionId::MotionArm));
    tick();
    REQUIRE(loop.state() == MotionState::Armed);
  }
  /// Servo torque as each servo has it, as torque_expected says and as the bus's flag says.
  void check_torque(const std::vector<int>& on_ids) {
    const LoopSnapshot& s = loop.last_snapshot();
    for (std::uint8_t id = 1; id <= 8; ++id) {
      const bool on = std::find(on_ids.begin(), on_ids.end(), id) != on_ids.end();
      INFO("servo " << int(id));
      CHECK(servo(id).torque_enabled() == on);
      CHECK((s.torque_expected[id - 1u] != 0) == on);
      CHECK(bus.feedback()[id - 1u].torque_enabled == on);
    }
  }
};

std::vector<int> all_but(int id) {
  std::vector<int> ids;
  for (int i = 1; i <= 8; ++i) {
    if (i != id) ids.push_back(i);
  }
  return ids;
}

}  // namespace

TEST_CASE("servo.ping reports model, firmware and round trip, also while a gait runs",
          "[control][servo]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(10);
  rig.said();
  rig.act(ActionId::ServoPing, 7);
  const std::string said = rig.said();
  INFO(said);
  CHECK_THAT(said, Contains("info: servo id 7 (module 6): ping ok, XM430-W350 firmware 46, "));
  CHECK_THAT(said, EndsWith(" ms\n"));
  CHECK(rig.loop.state() == MotionState::Running);
  rig.bus.chain().faults().silent_ids = {7};
  rig.act(ActionId::ServoPing, 7);
  CHECK_THAT(rig.said(),
             Contains("warning: servo id 7 (module 6): ping failed: no reply from id 7"));
}

TEST_CASE("Every servo action refuses no id and an unknown id", "[control][servo]") {
  const ActionId action = GENERATE(ActionId::ServoPing, ActionId::ServoLed, ActionId::ServoTorque,
                                   ActionId::ServoInspect, ActionId::ServoReboot);
  const std::string name(action_info(action).name);
  INFO(name);
  Rig rig;
  rig.arm();
  rig.said();
  rig.act(action, -1);
  std::string said = rig.said();
  CHECK_THAT(said, Contains("warning: " + name + " refused: no servo id given (" + name + " ID"));
  rig.act(action, 42);
  said = rig.said();
  CHECK_THAT(said, Contains("warning: " + name + " refused: no servo with id 42 in this robot"));
  // Nothing happened to any servo.
  rig.tick(5);
  CHECK_FALSE(rig.bus.rebooting());
  CHECK(rig.loop.last_snapshot().details.module == -1);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK(rig.servo(id).control_table()[65] == 0);
  rig.check_torque(all_but(0));
}

TEST_CASE("servo.led toggles one servo's LED at any time", "[control][servo]") {
  Rig rig;
  rig.act(ActionId::ServoLed, 3);
  CHECK(rig.servo(3).control_table()[65] == 1);
  CHECK(rig.loop.last_snapshot().feedback[2].led_on);
  CHECK_THAT(rig.said(), Contains("action: servo id 3 (module 2): LED on"));
  rig.arm_and_start();
  rig.act(ActionId::ServoLed, 3);
  CHECK(rig.servo(3).control_table()[65] == 0);
  CHECK_FALSE(rig.loop.last_snapshot().feedback[2].led_on);
  CHECK_THAT(rig.said(), Contains("action: servo id 3 (module 2): LED off"));
  CHECK(rig.loop.state() == MotionState::Running);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK(rig.servo(id).control_table()[65] == 0);
}

TEST_CASE("servo.torque switches one servo while armed, the others hold, arming restores all",
          "[control][servo]") {
  Rig rig;
  rig.arm();
  rig.said();
  rig.act(ActionId::ServoTorque, 4);
  CHECK_THAT(rig.said(), Contains("action: servo id 4 (module 3): torque off"));
  CHECK(rig.loop.state() == MotionState::Armed);
  rig.check_torque(all_but(4));

  // Nothing may start with a limp joint.
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK_THAT(rig.said(), Contains("motion.start refused: servo id 4 has no torque"));

  // Turned by hand while limp, then on again: it holds where it is now, the others where they
  // were.
  const std::vector<double> before = rig.goals();
  rig.bus.chain().servo(4)->set_present_position(2048 + 300);  // about 26 degrees
  rig.tick(2);
  const double moved_to = rig.bus.feedback()[3].position_deg;
  REQUIRE(std::abs(moved_to - before[3]) > 10.0);
  rig.act(ActionId::ServoTorque, 4);
  CHECK_THAT(rig.said(), Contains("action: servo id 4 (module 3): torque on, holding its present"));
  rig.check_torque(all_but(0));
  rig.tick(20);
  CHECK(rig.loop.goal_deg()[3] == Approx(moved_to).margin(0.5));
  CHECK(rig.bus.feedback()[3].position_deg == Approx(moved_to).margin(0.5));
  for (std::size_t n = 0; n < 8; ++n) {
    if (n != 3) CHECK(rig.loop.goal_deg()[n] == before[n]);
  }

  // Off again, then motion.arm: every servo has torque.
  rig.act(ActionId::ServoTorque, 4);
  rig.check_torque(all_but(4));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
  rig.check_torque(all_but(0));
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Running);
}

TEST_CASE("servo.torque while disarmed holds one servo, arming and disarming take all",
          "[control][servo]") {
  Rig rig;
  rig.act(ActionId::ServoTorque, 2);
  CHECK(rig.loop.state() == MotionState::Disarmed);
  rig.check_torque({2});
  CHECK(rig.servo(2).goal_position_ticks() == rig.servo(2).present_position_ticks());
  rig.arm();
  rig.check_torque(all_but(0));
  rig.send(command(ActionId::MotionDisarm));
  rig.tick();
  rig.check_torque({});
  rig.act(ActionId::ServoTorque, 2);
  rig.act(ActionId::ServoTorque, 2);
  rig.check_torque({});
}

TEST_CASE("servo.torque is refused while anything runs and while latched", "[control][servo]") {
  Rig rig;
  rig.arm_and_start();
  rig.said();
  rig.act(ActionId::ServoTorque, 5);
  CHECK_THAT(rig.said(), Contains("servo.torque 5 refused: a gait is running"));
  rig.check_torque(all_but(0));
  rig.send(command(ActionId::MotionStop));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Stopping);
  rig.act(ActionId::ServoTorque, 5);
  CHECK_THAT(rig.said(), Contains("servo.torque 5 refused: a gait is running"));
  rig.send(command(ActionId::MotionEstop));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::EStop);
  rig.said();
  rig.act(ActionId::ServoTorque, 5);
  CHECK_THAT(rig.said(), Contains("servo.torque 5 refused: clear the fault first"));
  rig.check_torque(all_but(0));
}

TEST_CASE("servo.inspect reads one servo's table into the snapshot at any time",
          "[control][servo]") {
  Rig rig;
  rig.arm_and_start();
  rig.act(ActionId::ServoLed, 6);
  rig.said();
  rig.act(ActionId::ServoInspect, 6);
  // One block per tick: the result comes a few ticks later; the gait never paused.
  const ServoDetails* d = &rig.loop.last_snapshot().details;
  int ticks = 0;
  while (d->module == -1 && ticks < 10) {
    rig.tick();
    ++ticks;
    CHECK(rig.loop.state() == MotionState::Running);
  }
  REQUIRE(d->module == 5);
  CHECK(ticks <= 3);
  CHECK(d->ok);
  CHECK(d->read_at_s == Approx(rig.loop.last_snapshot().t_s));
  CHECK(d->count == inspect_items().size());
  auto value = [&](std::string_view name) {
    for (std::size_t i = 0; i < d->count; ++i) {
      if (d->values[i].name == name) return d->values[i].value;
    }
    FAIL("no " << name);
    return 0.0;
  };
  CHECK(value("ID") == 6);
  CHECK(value("LED") == 1);
  CHECK(value("Torque Enable") == 1);
  CHECK_THAT(
      rig.said(),
      Contains("info: servo id 6 (module 5): control table read, 30 values (servo.inspect)"));

  rig.bus.chain().faults().silent_ids = {2};
  rig.act(ActionId::ServoInspect, 2);
  for (int i = 0; i < 10 && d->module != 1; ++i) rig.tick();
  REQUIRE(d->module == 1);
  CHECK_FALSE(d->ok);
  CHECK(std::string(d->error.data()) == "no reply from id 2");
  CHECK_THAT(rig.said(),
             Contains("warning: servo id 2 (module 1): control table read failed: no reply"));
}
