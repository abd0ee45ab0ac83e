// The control loop on Protocol 1.0 servos (AX-12A, in the dry run): arming is not refused for the
// missing Bus Watchdog (the operator is warned once), a gait runs, servo.reboot is refused.
#include <catch2/catch.hpp>

#include <string>

#include "loop_rig.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

RobotModel ax12_robot() {
  RobotModel r = test::small_robot(8);
  r.servo_model = "ax-12a";
  r.protocol_version = 1.0;
  r.temperature_limit_c = 60.0;
  return r;
}

std::string all_events(const ControlLoop& loop) {
  std::string text;
  for (const auto& e : loop.last_snapshot().events) text += std::string(e.text_view()) + "\n";
  return text;
}

}  // namespace

TEST_CASE("On Protocol 1.0 servos arming goes ahead without a Bus Watchdog, with one warning",
          "[control][protocol1]") {
  test::LoopRig rig(ax12_robot(), {test::sine_gait("sidewinding", 20.0)});
  REQUIRE(rig.bus.protocol1() != nullptr);
  rig.tick(5);
  rig.arm_and_start();
  rig.tick(100);
  CHECK(rig.loop.state() == MotionState::Running);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK(rig.servo(id).torque_enabled());
  const std::string events = all_events(rig.loop);
  INFO(events);
  CHECK_THAT(events, Contains("Bus Watchdog not set: Protocol 1.0 servos have no Bus Watchdog"));
  // The gait moves the joints through the Protocol 1.0 goals.
  double spread = 0.0;
  for (const ServoFeedback& f : rig.bus.feedback())
    spread = std::max(spread, std::abs(f.position_deg));
  CHECK(spread > 5.0);
}

TEST_CASE("On Protocol 1.0 servos servo.reboot is refused with the reason",
          "[control][protocol1]") {
  test::LoopRig rig(ax12_robot(), {test::sine_gait("sidewinding", 20.0)});
  rig.tick(5);
  Command c = command(ActionId::ServoReboot);
  c.servo_id = 3;
  rig.send(c);
  rig.tick(2);
  CHECK_THAT(all_events(rig.loop), Contains("servo.reboot 3 refused") && Contains("no REBOOT"));
}
