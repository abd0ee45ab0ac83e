// The Dynamixel bus's slow work in bounded steps (reboot, reconnect), its Bus Watchdog and its
// torque bookkeeping, against simulated servos on a wire the test controls.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <optional>

#include "bus_wire.hpp"
#include "snake/bus/dynamixel_bus.hpp"

using namespace snake;
using namespace snake::bus_test;
using Catch::Matchers::Contains;

// ---- Defect 8: slow work in bounded steps -----------------------------------------------------

TEST_CASE("A reboot advances one short transaction per call and ends with the servo set up",
          "[bus][reboot]") {
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  REQUIRE(rig.bus.configure().ok());
  double t = 0.0;
  rig.tick(t += 0.01);
  REQUIRE(rig.bus.set_torque(true).ok());
  rig.servo(3).inject_hardware_error(static_cast<std::uint8_t>(dxl2::HardwareError::Overheating));
  rig.tick(t += 0.01);
  REQUIRE(rig.bus.feedback()[2].alert);

  std::size_t sent = rig.wire.written.size();
  std::string why;
  REQUIRE(rig.bus.start_reboot(2, t, why));
  CHECK(rig.wire.written.size() - sent == 1);  // the REBOOT
  CHECK(rig.bus.rebooting() == std::optional<std::size_t>(2));
  CHECK_FALSE(rig.bus.start_reboot(1, t, why));  // one at a time
  CHECK_THAT(why, Contains("servo id 3 is still rebooting"));
  CHECK_FALSE(rig.bus.feedback()[2].torque_enabled);

  std::optional<BusResult> result;
  int calls = 0;
  while (!result && calls < 1000) {
    t += 0.01;  // one call per tick
    rig.wire.now_s = std::max(rig.wire.now_s, t);
    sent = rig.wire.written.size();
    result = rig.bus.step_reboot(t);
    CHECK(rig.wire.written.size() - sent <= 1);
    ++calls;
  }
  REQUIRE(result);
  INFO(result->message);
  CHECK(result->ok());
  CHECK(calls > 5);  // the servo took its boot time, then the settings went one by one
  CHECK_FALSE(rig.bus.rebooting());
  CHECK_FALSE(rig.bus.step_reboot(t));
  const sim::SimulatedServo& s = rig.servo(3);
  CHECK(s.hardware_error_status() == 0);
  CHECK_FALSE(s.torque_enabled());
  CHECK(s.goal_position_ticks() == s.present_position_ticks());
  CHECK(dxl2::decode_u32(s.control_table(), 112) != 0);  // profile re-applied
  CHECK_FALSE(rig.bus.feedback()[2].torque_enabled);
  CHECK(rig.bus.feedback()[1].torque_enabled);
}

TEST_CASE("A rebooted servo that never answers ends the reboot at its deadline, with the time",
          "[bus][reboot]") {
  const RobotModel r = robot(4);
  DynamixelBusOptions options;
  options.reboot_timeout_s = 0.5;
  Rig rig(r, chain_of(r), options);
  rig.bus.open();
  double t = 1.0;
  rig.tick(t);
  std::string why;
  REQUIRE(rig.bus.start_reboot(0, t, why));
  rig.wire.chain.faults().silent_ids = {1};
  std::optional<BusResult> result;
  int calls = 0;
  while (!result && calls < 1000) {
    t += 0.01;
    rig.wire.now_s = std::max(rig.wire.now_s, t);
    result = rig.bus.step_reboot(t);
    ++calls;
  }
  REQUIRE(result);
  CHECK(result->status == BusStatus::Partial);
  CHECK_THAT(result->message, Contains("servo id 1 did not answer within 0.5 s after REBOOT"));
  CHECK(t >= 1.5);
  CHECK(t < 1.6);
}

TEST_CASE("A reconnect is one open attempt per interval, then one transaction per call",
          "[bus][reconnect]") {
  const RobotModel r = robot(4);
  sim::ChainConfig config = chain_of(r);
  config.servos[2].model = "xl430-w250";  // a finding the re-scan must repeat
  Rig rig(r, config);
  rig.bus.open();
  rig.bus.configure();
  double t = 0.0;
  REQUIRE(rig.tick(t += 0.01).status != BusStatus::Fault);
  REQUIRE(rig.bus.set_torque(true).status != BusStatus::Fault);
  rig.wire.plugged = false;
  REQUIRE(rig.tick(t += 0.01).status == BusStatus::Fault);
  // The servos lose their settings while away (a power cycle).
  for (std::uint8_t id = 1; id <= 4; ++id) rig.servo(id).reboot();
  const int opens = rig.wire.opens;
  for (int call = 0; call < 10; ++call) CHECK_FALSE(rig.bus.try_reconnect(t += 0.01));
  t += 0.5;  // longer than a servo takes to boot (the model's boot time)
  rig.wire.plugged = true;
  bool back = false;
  int calls = 0;
  while (!back && calls < 500) {
    t += 0.01;
    rig.wire.now_s = std::max(rig.wire.now_s, t);
    rig.wire.chain.advance(rig.wire.now_s);
    const std::size_t sent = rig.wire.written.size();
    back = rig.bus.try_reconnect(t);
    CHECK(rig.wire.written.size() - sent <= 1);
    ++calls;
  }
  REQUIRE(back);
  CHECK(rig.wire.opens - opens <= 1 + static_cast<int>(calls * 0.01 / 0.5) + 1);
  CHECK(rig.bus.health().connected);
  CHECK(rig.bus.health().reconnects == 1);
  CHECK(rig.bus.last_scan().servos_found == 4);
  CHECK(has_error(rig.bus.last_scan(), "servo id 3 is model 1060"));
  for (std::uint8_t id = 1; id <= 4; ++id) {
    CHECK(dxl2::decode_u32(rig.servo(id).control_table(), 112) != 0);  // configured again
    CHECK_FALSE(rig.servo(id).torque_enabled());
  }
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.torque_enabled);
  CHECK(rig.tick(t += 0.01).ok());
}

// ---- Bus Watchdog -----------------------------------------------------------------------------

TEST_CASE("Bus Watchdog is a SYNC_WRITE of 20 ms units to address 98, cleared with 0 first",
          "[bus][watchdog]") {
  const RobotModel r = robot(3);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  const std::vector<std::uint8_t> ids{1, 2, 3};
  auto sync_write = [&](std::uint8_t units) {
    std::vector<std::uint8_t> out;
    const std::vector<std::uint8_t> data(3, units);
    REQUIRE(dxl2::encode_sync_write(98, 1, ids, data, out));
    return out;
  };
  std::size_t sent = rig.wire.written.size();
  REQUIRE(rig.bus.set_bus_watchdog(0.1).ok());
  REQUIRE(rig.wire.written.size() == sent + 2);
  CHECK(rig.wire.written[sent] == sync_write(0));
  CHECK(rig.wire.written[sent + 1] == sync_write(5));
  CHECK(rig.servo(2).control_table()[98] == 5);

  sent = rig.wire.written.size();
  REQUIRE(rig.bus.set_bus_watchdog(0.021).ok());  // rounded up
  CHECK(rig.wire.written.back() == sync_write(2));
  REQUIRE(rig.bus.set_bus_watchdog(1e-6).ok());  // never "off" for a positive time
  CHECK(rig.wire.written.back() == sync_write(1));
  REQUIRE(rig.bus.set_bus_watchdog(2.54).ok());
  CHECK(rig.wire.written.back() == sync_write(127));

  sent = rig.wire.written.size();
  REQUIRE(rig.bus.set_bus_watchdog(0.0).ok());
  REQUIRE(rig.wire.written.size() == sent + 1);
  CHECK(rig.wire.written.back() == sync_write(0));

  sent = rig.wire.written.size();
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(), -0.1, 2.6, 1e9}) {
    INFO(bad);
    const BusResult refused = rig.bus.set_bus_watchdog(bad);
    CHECK(refused.status == BusStatus::Fault);
    CHECK_THAT(refused.message, Contains("nothing sent"));
  }
  CHECK(rig.wire.written.size() == sent);
  CHECK(rig.bus.health().connected);  // a refusal, not a bus failure
}

TEST_CASE("After a watchdog stop, re-arming clears it and goals move the servos again",
          "[bus][watchdog]") {
  const RobotModel r = robot(2);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  rig.bus.configure();
  double t = 0.0;
  rig.tick(t += 0.01);
  REQUIRE(rig.bus.set_torque(true).ok());
  REQUIRE(rig.bus.set_bus_watchdog(0.1).ok());
  // The console dies: the bus goes quiet for longer than the watchdog.
  t += 0.5;
  rig.wire.now_s = t;
  rig.wire.chain.advance(t);
  const std::vector<double> goals{20.0, 20.0};
  for (int i = 0; i < 50; ++i) rig.tick(t += 0.01, &goals);
  CHECK(rig.bus.feedback()[0].position_deg < 10.0);  // stopped: goal writes refused
  // Re-arming: Bus Watchdog 0 (inside set_torque), goal = present, torque, then the watchdog.
  REQUIRE(rig.bus.set_torque(true).ok());
  REQUIRE(rig.bus.set_bus_watchdog(0.1).ok());
  for (int i = 0; i < 200; ++i) rig.tick(t += 0.01, &goals);
  CHECK(rig.bus.feedback()[0].position_deg == Approx(20.0).margin(1.0));
}

// ---- Torque tracking and goals ------------------------------------------------------------------

TEST_CASE("torque_enabled follows what each servo confirmed", "[bus][torque]") {
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  rig.bus.configure();
  double t = 0.0;
  rig.tick(t += 0.01);
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.torque_enabled);
  REQUIRE(rig.bus.set_torque(true).ok());
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK(f.torque_enabled);
  REQUIRE(rig.bus.set_torque(false).ok());
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.torque_enabled);

  // A latched overload (listed in Shutdown) keeps servo 3's torque off whatever is written.
  rig.servo(3).inject_hardware_error(static_cast<std::uint8_t>(dxl2::HardwareError::Overload));
  rig.tick(t += 0.01);
  const BusResult armed = rig.bus.set_torque(true);
  CHECK(armed.status == BusStatus::Partial);
  CHECK_THAT(armed.message, Contains("torque did not come on at ids 3"));
  CHECK_FALSE(rig.bus.feedback()[2].torque_enabled);
  CHECK(rig.bus.feedback()[0].torque_enabled);
  CHECK(rig.bus.feedback()[3].torque_enabled);
}

TEST_CASE("write_goals refuses a goal that is not finite and sends nothing", "[bus][torque]") {
  const RobotModel r = robot(3);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity(),
                     -std::numeric_limits<double>::infinity()}) {
    const std::size_t sent = rig.wire.written.size();
    const BusResult r2 = rig.bus.write_goals(std::vector<double>{0.0, bad, 0.0});
    CHECK(r2.status == BusStatus::Fault);
    CHECK_THAT(r2.message, Contains("module 1") && Contains("not a finite number"));
    CHECK(rig.wire.written.size() == sent);
  }
  CHECK(rig.bus.health().connected);
  CHECK(rig.bus.write_goals(std::vector<double>{0.0, 1.0, 2.0}).ok());
}
