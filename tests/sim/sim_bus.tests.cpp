// SimBus, the dry run's bus: the profile's servo model is what is simulated, and the ServoBus
// seams reach the Dynamixel bus in front of the simulated servos.

#include "snake/sim/sim_bus.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>

using namespace snake;
using Catch::Matchers::Contains;

namespace {

RobotModel robot(const std::string& servo_model, std::size_t modules = 4) {
  RobotModel r;
  r.name = "test";
  r.servo_model = servo_model;
  for (std::size_t n = 0; n < modules; ++n) {
    r.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  return r;
}

std::string findings(const ScanReport& report) {
  std::string all;
  for (const auto& f : report.findings) all += f.message + "\n";
  return all;
}

/// Servos without a body: the units tests set each load themselves, and the locomotion model's
/// joint loads (sim_world.tests.cpp) would add to it.
SimBusOptions units_only() {
  SimBusOptions o;
  o.locomotion = false;
  return o;
}

}  // namespace

// Defect 6 (dry-run side): every profile model became an XM430-W350 in the dry run.
TEST_CASE("A dry run simulates the profile's servo model: PING reports it and the scan accepts it",
          "[sim]") {
  const auto [name, number] = GENERATE(table<std::string, int>(
      {{"xl430-w250", 1060}, {"xm430-w350", 1020}, {"xm430-w210", 1030}, {"xm540-w270", 1120}}));
  CAPTURE(name);
  const RobotModel r = robot(name);
  SimBus bus(r);
  for (const sim::SimulatedServo& s : bus.chain().servos()) CHECK(s.model_number() == number);
  const ScanReport report = bus.open();
  CHECK(report.all_found());
  CHECK_FALSE(report.blocks_arming());
  CHECK_THAT(findings(report), !Contains("but the robot profile says"));
}

TEST_CASE("An XL430 dry run reports Present Load in 0.1 % units, not a current in mA", "[sim]") {
  const RobotModel r = robot("xl430-w250");
  SimBus bus(r, units_only());
  REQUIRE_FALSE(bus.open().blocks_arming());
  REQUIRE(bus.configure().ok());
  sim::SimulatedServo& servo = *bus.chain().servo(1);
  servo.set_load_ma(700.0);  // half the XL430-W250's 1.4 A stall current
  REQUIRE(bus.set_torque(true).ok());
  double t = 0.0;
  for (int i = 0; i < 50; ++i) bus.read_feedback(t += 0.01);
  // 50.0 % of the maximum load is 500 units of 0.1 %; as a current it would be 700 / 2.69 = 260.
  CHECK(std::abs(servo.present_current_units() - 500) <= 5);
  const ServoModelInfo& model = servo.model();
  CHECK_FALSE(model.current_ma(servo.present_current_units()).has_value());
  CHECK(std::abs(*model.load_percent(servo.present_current_units()) - 50.0) <= 0.5);
  // What the console sees: a load, never a current in mA.
  const ServoFeedback& f = bus.feedback()[0];
  CHECK_FALSE(f.current_sensed);
  CHECK(f.current_ma == 0.0);
  CHECK(std::abs(f.load_percent - 50.0) <= 0.5);
}

TEST_CASE("An XM430 dry run reports Present Current in 2.69 mA units", "[sim]") {
  const RobotModel r = robot("xm430-w350");
  SimBus bus(r, units_only());
  REQUIRE_FALSE(bus.open().blocks_arming());
  REQUIRE(bus.configure().ok());
  sim::SimulatedServo& servo = *bus.chain().servo(1);
  servo.set_load_ma(700.0);
  REQUIRE(bus.set_torque(true).ok());
  double t = 0.0;
  for (int i = 0; i < 50; ++i) bus.read_feedback(t += 0.01);
  CHECK(std::abs(servo.present_current_units() - 260) <= 3);  // 700 / 2.69
  CHECK(std::abs(*servo.model().current_ma(servo.present_current_units()) - 700.0) <= 8.0);
  CHECK(bus.feedback()[0].current_sensed);
  CHECK(std::abs(bus.feedback()[0].current_ma - 700.0) <= 8.0);
}

TEST_CASE("SimBus hands the scan, the watchdog and the stepwise reboot to its Dynamixel bus",
          "[sim]") {
  const RobotModel r = robot("xm430-w350");
  SimBus bus(r);
  REQUIRE_FALSE(bus.open().blocks_arming());
  CHECK(&bus.last_scan() == &bus.dynamixel().last_scan());
  CHECK(bus.set_bus_watchdog(0.1).status == bus.dynamixel().set_bus_watchdog(0.1).status);
  REQUIRE(bus.configure().ok());
  REQUIRE(bus.set_torque(true).ok());
  double t = 0.0;
  bus.read_feedback(t += 0.01);
  std::string why;
  REQUIRE(bus.start_reboot(2, t, why));
  std::optional<BusResult> done;
  // A reboot takes the servo's boot time (0.4 s) plus a few transactions; 5 s is generous.
  for (int tick = 0; tick < 500 && !done; ++tick) {
    CHECK(bus.rebooting() == bus.dynamixel().rebooting());
    done = bus.step_reboot(t += 0.01);
  }
  REQUIRE(done);
  CHECK(done->ok());
  CHECK_FALSE(bus.rebooting().has_value());
  const sim::SimulatedServo& servo = *bus.chain().servo(3);
  CHECK(servo.listening());
  CHECK_FALSE(servo.torque_enabled());
  CHECK(std::abs(servo.goal_position_ticks() - servo.present_position_ticks()) <= 1);
}

TEST_CASE("SimBus answers the servo actions from each simulated servo's own state", "[sim]") {
  const RobotModel r = robot("xm430-w350", 4);
  SimBus bus(r);
  bus.open();
  REQUIRE(bus.configure().ok());
  double t = 0.01;
  bus.read_feedback(t);
  PingReply ping;
  REQUIRE(bus.ping(3, ping).ok());
  CHECK(ping.model_number == 1020);
  CHECK(ping.round_trip_s > 0.0);
  // LED and torque are each servo's own.
  REQUIRE(bus.set_led(1, true).ok());
  REQUIRE(bus.set_servo_torque(2, true).ok());
  CHECK(bus.chain().servo(2)->control_table()[65] == 1);
  CHECK(bus.chain().servo(1)->control_table()[65] == 0);
  CHECK(bus.chain().servo(3)->torque_enabled());
  CHECK_FALSE(bus.chain().servo(4)->torque_enabled());
  CHECK(bus.feedback()[2].torque_enabled);
  CHECK_FALSE(bus.feedback()[3].torque_enabled);
  bus.chain().servo(3)->set_temperature_c(47.0);
  // The table read comes back in steps, in the bus's virtual time.
  std::string why;
  REQUIRE(bus.start_inspect(2, t, why));
  ServoDetails d;
  std::optional<BusResult> done;
  for (int i = 0; i < 10 && !done; ++i) done = bus.step_inspect(t += 0.01, d);
  REQUIRE(done);
  REQUIRE(done->ok());
  auto value = [&](std::string_view name) {
    for (std::size_t i = 0; i < d.count; ++i) {
      if (d.values[i].name == name) return d.values[i].value;
    }
    FAIL("no " << name);
    return 0.0;
  };
  CHECK(value("ID") == 3);
  CHECK(value("Torque Enable") == 1);
  CHECK(value("LED") == 0);
  CHECK(value("Present Temperature") == 47);
}
