// The supervisor against simulated servos: one test per row of shared/reference/safety.md that
// the control layer owns. Ticks are driven directly with a virtual clock: no threads, no sleeps.

#include "snake/control/control_loop.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "loop_rig.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using snake::test::command;

namespace {

RobotModel robot(StopPolicy policy = StopPolicy::Hold) {
  return test::small_robot(8, policy);
}
GaitSpec wave(const char* name, double amplitude, double phase = 45.0) {
  return test::sine_gait(name, amplitude, phase);
}

Command reboot_command(int servo_id) {
  Command c = command(ActionId::ServoReboot);
  c.servo_id = servo_id;
  return c;
}

/// A loop on simulated servos with a virtual clock at 100 Hz.
struct Rig : test::LoopRig {
  explicit Rig(StopPolicy policy = StopPolicy::Hold)
      : LoopRig(robot(policy), {wave("sidewinding", 25.0), wave("rolling", 15.0, 90.0)}) {}
};

}  // namespace

TEST_CASE("At start-up the console only observes until the operator arms", "[control]") {
  Rig rig;
  const std::int32_t goal_before = rig.servo(3).goal_position_ticks();
  rig.send(command(ActionId::MotionStart));
  rig.tick(50);
  CHECK(rig.loop.state() == MotionState::Disarmed);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
  CHECK(rig.servo(3).goal_position_ticks() == goal_before);
  CHECK_THAT(std::string(rig.loop.last_snapshot().events.back().text_view()),
             Contains("arm first"));
}

TEST_CASE("Arming holds the present pose with no lunge", "[control]") {
  Rig rig;
  rig.tick(5);
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  REQUIRE(rig.loop.state() == MotionState::Armed);
  for (std::uint8_t id = 1; id <= 8; ++id) {
    CHECK(rig.servo(id).torque_enabled());
    CHECK(std::abs(rig.servo(id).goal_position_ticks() - rig.servo(id).present_position_ticks()) <=
          1);
  }
  rig.tick(100);
  for (std::size_t n = 0; n < 8; ++n) {
    CHECK(rig.loop.goal_deg()[n] == Approx(rig.bus.feedback()[n].position_deg).margin(0.3));
  }
}

TEST_CASE("The stop key stops the gait within one tick and stays latched", "[control]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(150);
  rig.loop.request_estop();
  rig.tick();
  CHECK(rig.loop.state() == MotionState::EStop);
  const std::vector<double> frozen(rig.loop.goal_deg().begin(), rig.loop.goal_deg().end());
  rig.tick(50);
  for (std::size_t n = 0; n < 8; ++n) CHECK(rig.loop.goal_deg()[n] == frozen[n]);
  CHECK(rig.servo(2).torque_enabled());  // hold policy
  rig.send(command(ActionId::MotionStart));
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::EStop);  // latched
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
}

TEST_CASE("With the limp policy the stop cuts torque", "[control]") {
  Rig rig(StopPolicy::Limp);
  rig.arm_and_start();
  rig.tick(20);
  rig.send(command(ActionId::MotionEstop));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::EStop);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
}

TEST_CASE("Motion started by a held key ramps to a stop when the input lease lapses", "[control]") {
  Rig rig;
  rig.arm_and_start(/*held=*/true);
  // Key repeats every 50 ms keep it going.
  for (int i = 0; i < 20; ++i) {
    rig.send(command(ActionId::MotionStart, {}, 0.0, true));
    rig.tick(5);
  }
  CHECK(rig.loop.state() == MotionState::Running);
  // Released (the last repeat was handled 4 ticks ago): the 300 ms lease runs out, then a
  // 200 ms ramp, then a hold with torque on.
  int lapse = 4;
  while (rig.loop.state() == MotionState::Running && lapse < 100) {
    rig.tick();
    ++lapse;
  }
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK(lapse >= 30);
  CHECK(lapse <= 32);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("input lease expired"));
  int ramp = 0;
  while (rig.loop.state() == MotionState::Stopping && ramp < 100) {
    rig.tick();
    ++ramp;
  }
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(ramp <= 21);  // "within about 200 ms"
  CHECK(rig.servo(1).torque_enabled());
  const std::vector<double> held(rig.loop.goal_deg().begin(), rig.loop.goal_deg().end());
  rig.tick(20);
  for (std::size_t n = 0; n < 8; ++n) CHECK(rig.loop.goal_deg()[n] == Approx(held[n]));
}

TEST_CASE("A latched start does not depend on the lease", "[control]") {
  Rig rig;
  rig.arm_and_start(/*held=*/false);
  rig.tick(100);
  CHECK(rig.loop.state() == MotionState::Running);
}

TEST_CASE("Feedback stale longer than the watchdog is a fault", "[control]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(50);
  rig.bus.chain().faults().silent_ids = {4};
  int ticks = 0;
  while (rig.loop.state() == MotionState::Running && ticks < 100) {
    rig.tick();
    ++ticks;
  }
  CHECK(rig.loop.state() == MotionState::Fault);
  CHECK(ticks >= 10);  // not before 100 ms
  CHECK(ticks <= 12);  // and within a tick or two after
  CHECK_THAT(std::string(rig.loop.reason()), Contains("servo id 4 (module 3)"));
  CHECK(rig.bus.feedback()[3].stale);
  CHECK(rig.bus.feedback()[3].position_deg != 0.0);  // stale, never zeroed
}

TEST_CASE("An unplugged bus is a fault at once, after a reconnect the fault stays latched",
          "[control]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(30);
  rig.bus.set_plugged_in(false);
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Fault);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("bus fault"));
  rig.tick(100);  // stays faulted while unplugged, without spinning (each tick returns at once)
  CHECK(rig.loop.state() == MotionState::Fault);
  rig.bus.set_plugged_in(true);
  rig.tick(150);  // the re-scan advances one short transaction per tick
  // Back, but a latch survives everything except a clear.
  CHECK(rig.loop.state() == MotionState::Fault);
  CHECK_FALSE(rig.loop.last_snapshot().torque_on);
  rig.send(command(ActionId::MotionStart));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Fault);
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Disarmed);
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
  // Re-seeded: arming again holds where the servos are.
  rig.send(command(ActionId::MotionArm));
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Armed);
  for (std::size_t n = 0; n < 8; ++n) {
    CHECK(rig.loop.goal_deg()[n] == Approx(rig.bus.feedback()[n].position_deg).margin(0.5));
  }
}

TEST_CASE("A servo hardware error stops the gait within a cycle and only a reboot clears it",
          "[control]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(50);
  rig.bus.chain().servo(6)->set_temperature_c(85.0);  // the firmware's limit is 80 C
  rig.tick(2);
  CHECK(rig.loop.state() == MotionState::Fault);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("servo id 6 (module 5) hardware error"));
  rig.send(command(ActionId::MotionClearFault));
  rig.tick();
  // Still latched in the servo: the clear is refused (re-arming would fault again at once).
  rig.tick();
  CHECK(rig.loop.state() == MotionState::Fault);
  rig.bus.chain().servo(6)->set_temperature_c(40.0);
  Command reboot = command(ActionId::ServoReboot);
  reboot.servo_id = 6;
  rig.send(command(ActionId::MotionDisarm));
  rig.send(command(ActionId::MotionClearFault));
  rig.send(reboot);
  rig.tick();
  for (int guard = 0; rig.bus.rebooting() && guard < 200; ++guard) rig.tick();
  rig.tick(3);
  CHECK(rig.bus.feedback()[5].hardware_error == 0);
  CHECK(rig.loop.state() == MotionState::Disarmed);
  rig.send(command(ActionId::MotionArm));
  rig.tick(2);
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.servo(6).torque_enabled());
}

TEST_CASE("Rising temperature derates the amplitude and stops the gait before the limit",
          "[control]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(100);
  double full = 0.0;
  for (int i = 0; i < 200; ++i) {
    rig.tick();
    full = std::max(full, std::abs(rig.loop.last_snapshot().desired_deg[2]));
  }
  rig.bus.chain().servo(3)->set_ambient_c(62.5);
  rig.bus.chain().servo(3)->set_temperature_c(62.5);  // warn at 60, derate to 65
  rig.tick(300);
  CHECK(rig.loop.state() == MotionState::Running);
  CHECK(rig.loop.last_snapshot().thermal_warning);
  CHECK(rig.loop.last_snapshot().derate == Approx(0.75).margin(0.05));
  double derated = 0.0;
  for (int i = 0; i < 200; ++i) {
    rig.tick();
    derated = std::max(derated, std::abs(rig.loop.last_snapshot().desired_deg[2]));
  }
  // The servo keeps warming a little under load, so the factor slides on below 0.75.
  CHECK(derated < 0.8 * full);
  CHECK(derated > 0.6 * full);
  rig.bus.chain().servo(3)->set_ambient_c(66.0);
  rig.bus.chain().servo(3)->set_temperature_c(66.0);
  // Temperature is a slow item of the compact feedback: read every 0.1 s (10 ticks).
  rig.tick(11);
  CHECK(rig.loop.state() == MotionState::Stopping);
  CHECK_THAT(std::string(rig.loop.reason()), Contains("stopping before the firmware cuts torque"));
  rig.tick(30);
  CHECK(rig.loop.state() == MotionState::Armed);
}

TEST_CASE("A live edit out of range is clamped and ramped and never stepped", "[control]") {
  Rig rig;
  rig.arm_and_start();
  rig.tick(10);
  const auto& paths = rig.loop.param_paths(0);
  const std::size_t amp = static_cast<std::size_t>(
      std::find(paths.begin(), paths.end(), "lateral.amplitude_deg") - paths.begin());
  REQUIRE(amp < paths.size());
  rig.send(command(ActionId::GaitSet, "lateral.amplitude_deg", 500.0));
  rig.tick();
  const LoopSnapshot& s = rig.loop.last_snapshot();
  CHECK(s.param_target[amp] == 90.0);  // the default range's maximum
  CHECK(s.param_value[amp] < 27.0);    // one tick of ramp, not a step
  rig.tick(300);
  CHECK(rig.loop.last_snapshot().param_value[amp] == 90.0);
}

TEST_CASE("Whatever the operator does no tick moves a joint beyond the limiter", "[control]") {
  Rig rig;
  rig.arm_and_start();
  std::vector<double> previous(rig.loop.goal_deg().begin(), rig.loop.goal_deg().end());
  std::vector<double> previous_v(8, 0.0);
  const double dt = Rig::kPeriod;
  // The tick that takes the stop may drop the speed to zero at once (the stop key's row of
  // safety.md: the robot holds within one tick); every other tick keeps the limiter's bounds.
  bool stopping_tick = false;
  auto check_tick = [&] {
    rig.tick();
    for (std::size_t n = 0; n < 8; ++n) {
      INFO("module " << n << ", tick " << rig.loop.ticks() << ", "
                     << motion_state_name(rig.loop.state()));
      REQUIRE(std::isfinite(rig.loop.goal_deg()[n]));
      const double v = (rig.loop.goal_deg()[n] - previous[n]) / dt;
      REQUIRE(std::abs(v) <= 240.0 + 1e-6);
      if (!stopping_tick) REQUIRE(std::abs(v - previous_v[n]) <= 3000.0 * dt + 1e-6);
      previous[n] = rig.loop.goal_deg()[n];
      previous_v[n] = v;
    }
    stopping_tick = false;
  };
  const std::vector<Command> storm = {
      command(ActionId::GaitSet, "vertical.amplitude_deg", 80.0),
      command(ActionId::GaitNext),
      command(ActionId::GaitFaster),
      command(ActionId::GaitFaster),
      command(ActionId::GaitReverse),
      command(ActionId::BodySwapAxes),
      command(ActionId::GaitSelect, "sidewinding"),
      command(ActionId::MotionStop),
      command(ActionId::MotionStart),
      command(ActionId::SteerLeft),
      command(ActionId::GaitSet, "lateral.phase_deg", -90.0),
      // The stop key while running, then everything an operator may try while latched.
      command(ActionId::MotionEstop),
      command(ActionId::MotionArm),
      command(ActionId::MotionStart),
      command(ActionId::MotionHome),
      command(ActionId::MotionClearFault),
      // Armed again: home, a reboot, arm, start, and the stop key during the start blend.
      command(ActionId::MotionHome),
      command(ActionId::MotionArm),
      command(ActionId::MotionStart),
      command(ActionId::MotionEstop),
      command(ActionId::MotionClearFault),
      command(ActionId::MotionStart),
      command(ActionId::MotionStop),
      command(ActionId::MotionEstop),
      command(ActionId::MotionClearFault),
      command(ActionId::MotionArm),
      command(ActionId::MotionHome),
      command(ActionId::MotionStart),
  };
  for (const Command& c : storm) {
    INFO(describe_command(c));
    rig.send(c);
    const bool estop = c.action == ActionId::MotionEstop;
    stopping_tick = estop;
    check_tick();
    if (estop) {
      // Latched and holding still: the goal does not change at all until the clear.
      REQUIRE(rig.loop.state() == MotionState::EStop);
      const std::vector<double> held(rig.loop.goal_deg().begin(), rig.loop.goal_deg().end());
      for (int i = 0; i < 36; ++i) {
        check_tick();
        for (std::size_t n = 0; n < 8; ++n) REQUIRE(rig.loop.goal_deg()[n] == held[n]);
      }
    } else {
      for (int i = 0; i < 36; ++i) check_tick();
    }
    if (c.action == ActionId::MotionClearFault) {
      CHECK(rig.loop.state() == MotionState::Armed);
    }
  }
  // Rebooting a servo needs the gait stopped: stop, reboot, clear, arm, start.
  for (const Command& c : {command(ActionId::MotionStop), command(ActionId::MotionHome),
                           reboot_command(3), command(ActionId::MotionClearFault),
                           command(ActionId::MotionArm), command(ActionId::MotionStart)}) {
    INFO(describe_command(c));
    rig.send(c);
    for (int i = 0; i < 60; ++i) check_tick();
  }
  CHECK(rig.loop.state() == MotionState::Running);
}

TEST_CASE("A script plays its commands at their times", "[control]") {
  Rig rig;
  rig.loop.set_script({{0.0, command(ActionId::MotionArm)},
                       {0.5, command(ActionId::MotionStart)},
                       {1.0, command(ActionId::GaitSelect, "rolling")},
                       {2.0, command(ActionId::MotionStop)}});
  rig.tick(40);
  CHECK(rig.loop.state() == MotionState::Armed);
  rig.tick(20);
  CHECK(rig.loop.state() == MotionState::Running);
  rig.tick(50);
  CHECK(rig.loop.last_snapshot().gait == 1);
  rig.tick(85);  // t = 1.95 s
  CHECK(rig.loop.state() == MotionState::Running);
  rig.tick(30);  // the stop at 2 s and its 200 ms ramp
  CHECK(rig.loop.state() == MotionState::Armed);
  CHECK(rig.loop.script_done());
}
