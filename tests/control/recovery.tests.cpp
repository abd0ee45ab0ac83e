// Recovering from a servo's hardware error from the console, as the dry run's --sim-overheat
// shows it: FAULT, servo.reboot ID, motion.clear_fault, motion.arm. Simulated servos, virtual
// time; the overheat is the simulated servo's own (it heats past its limit, then cools slowly).

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "loop_rig.hpp"
#include "snake/control/control_loop.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

struct Rig : test::LoopRig {
  explicit Rig(StopPolicy policy = StopPolicy::Hold)
      : LoopRig(test::small_robot(8, policy), {test::sine_gait("sidewinding", 20.0)}) {
    loop.enable_event_queue();
  }

  std::vector<ControlEvent> events() {
    std::vector<ControlEvent> out;
    while (const std::optional<ControlEvent> e = loop.pop_event()) out.push_back(*e);
    return out;
  }
};

Command servo_command(ActionId id, int servo_id) {
  Command c = command(id);
  c.servo_id = servo_id;
  return c;
}

void reboot(Rig& rig, int id) {
  rig.send(servo_command(ActionId::ServoReboot, id));
  rig.tick();
  for (int guard = 0; rig.bus.rebooting() && guard < 300; ++guard) rig.tick();
  REQUIRE_FALSE(rig.bus.rebooting());
  rig.tick(3);
}

/// Every servo has torque exactly as the snapshot says the console commanded it, and the state
/// agrees: without torque in the state, no servo has any.
void check_torque_as_the_state_says(Rig& rig) {
  const LoopSnapshot& s = rig.loop.last_snapshot();
  for (std::uint8_t id = 1; id <= 8; ++id) {
    INFO("servo " << int(id) << ", state " << motion_state_name(s.state));
    CHECK(rig.servo(id).torque_enabled() == (s.torque_expected[id - 1u] != 0));
    if (!s.torque_on) CHECK_FALSE(rig.servo(id).torque_enabled());
  }
}

std::string texts(const std::vector<ControlEvent>& events) {
  std::string all;
  for (const ControlEvent& e : events) all.append(e.text_view()).append("\n");
  return all;
}

}  // namespace

TEST_CASE("Overheated servo: reboot, clear, arm recovers with every servo's torque on",
          "[control][recovery]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(20);
  rig.bus.chain().servo(3)->force_overheat();
  for (int guard = 0; rig.loop.state() != MotionState::Fault && guard < 600; ++guard) rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Fault);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("servo.reboot 3"));
  CHECK(rig.loop.last_snapshot().fault_module == 2);
  rig.tick(2);
  // The firmware cut that servo's torque; the others hold.
  check_torque_as_the_state_says(rig);
  rig.events();

  // Rebooted at once, the servo is still past its limit and latches the error again: clearing
  // now would re-arm into the same fault. It says what is still wrong, and keeps holding.
  reboot(rig, 3);
  REQUIRE(rig.servo(3).present_temperature_c() > 80);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick(3);
  const std::string said = texts(rig.events());
  INFO(said);
  CHECK_THAT(said, Contains("servo id 3 (module 2) still has hardware error 0x04 (overheating"));
  CHECK_THAT(said, Contains("let it cool to 80 C or below, then servo.reboot 3"));
  CHECK(rig.loop.state() == MotionState::Fault);
  CHECK(rig.loop.last_snapshot().fault_module == 2);
  check_torque_as_the_state_says(rig);

  // Cooled below the firmware's limit (it cools by itself, slowly): reboot, clear, arm.
  for (int guard = 0; rig.servo(3).present_temperature_c() > 80 && guard < 4000; ++guard) {
    rig.tick();
  }
  REQUIRE(rig.servo(3).present_temperature_c() <= 80);
  reboot(rig, 3);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick(2);
  rig.send(command(ActionId::MotionArm));
  rig.tick(2);
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.loop.last_snapshot().fault_module == -1);
  for (std::uint8_t id = 1; id <= 8; ++id) {
    INFO("servo " << int(id));
    CHECK(rig.servo(id).torque_enabled());
    CHECK(rig.loop.last_snapshot().torque_expected[id - 1u] == 1);
  }
  check_torque_as_the_state_says(rig);
}

TEST_CASE("With the limp policy a clear while a servo is in error disarms and says why",
          "[control][recovery]") {
  Rig rig(StopPolicy::Limp);
  rig.arm_and_start();
  rig.tick(20);
  rig.bus.chain().servo(5)->inject_hardware_error(0x20);  // overload
  for (int guard = 0; rig.loop.state() != MotionState::Fault && guard < 50; ++guard) rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Fault);
  CHECK(rig.loop.last_snapshot().fault_module == 4);
  rig.tick(2);
  check_torque_as_the_state_says(rig);
  rig.events();
  // Limp already: clearing lets go of nothing, so it disarms; arming waits for the reboot.
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  CHECK(rig.loop.last_snapshot().fault_module == -1);
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  const std::string said = texts(rig.events());
  INFO(said);
  CHECK_THAT(said, Contains("servo id 5 (module 4) still has hardware error 0x20 (overload)"));
  CHECK_THAT(said, Contains("servo.reboot 5"));
  CHECK(rig.loop.state() == MotionState::Disarmed);
  check_torque_as_the_state_says(rig);
  reboot(rig, 5);
  rig.send(command(ActionId::MotionArm));
  rig.tick(2);
  CHECK(rig.loop.state() == MotionState::Armed);
  check_torque_as_the_state_says(rig);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK(rig.servo(id).torque_enabled());
}
