// A start on servos that are already holding (a previous run ended with --end hold): at the wire,
// the scan reads their Torque Enable and Goal Position, and configure() never cuts their torque.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "bus_wire.hpp"
#include "snake/bus/xseries_units.hpp"

using namespace snake;
using namespace snake::bus_test;
using Catch::Matchers::Contains;

namespace {

namespace xs = dxl2::xseries;

/// Ids the bus sent Torque Enable 0 to (WRITE, or SYNC_WRITE to all), in packet order.
std::vector<int> torque_off_writes(const Wire& wire) {
  std::vector<int> ids;
  for (const std::vector<std::uint8_t>& p : wire.written) {
    if (p.size() < 12) continue;
    const unsigned address = p[8] | (p[9] << 8U);
    if (address != xs::kTorqueEnable.address) continue;
    if (p[7] == static_cast<std::uint8_t>(dxl2::Instruction::Write) && p[10] == 0) {
      ids.push_back(p[4]);
    }
    if (p[7] == static_cast<std::uint8_t>(dxl2::Instruction::SyncWrite)) {
      const unsigned length = p[10] | (p[11] << 8U);
      for (std::size_t i = 12; length == 1 && i + 1 < p.size() - 2; i += 2) {
        if (p[i + 1] == 0) ids.push_back(p[i]);
      }
    }
  }
  return ids;
}

/// Torque on, as a previous console's --end hold left it (Goal Position = where it stands).
void hold(sim::SimulatedServo& s) {
  const std::uint8_t on = 1;
  REQUIRE(s.write(xs::kTorqueEnable.address, std::span<const std::uint8_t>(&on, 1)) == 0);
}

void set_mode(sim::SimulatedServo& s, std::uint8_t mode) {
  REQUIRE(s.write(xs::kOperatingMode.address, std::span<const std::uint8_t>(&mode, 1)) == 0);
}

}  // namespace

TEST_CASE("Servos found holding keep their torque through the scan and configure",
          "[bus][holding]") {
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  for (std::uint8_t id = 1; id <= 4; ++id) hold(rig.servo(id));
  const ScanReport report = rig.bus.open();
  REQUIRE(report.all_found());
  CHECK_FALSE(report.blocks_arming());
  REQUIRE(rig.bus.configure().ok());
  CHECK(torque_off_writes(rig.wire).empty());
  REQUIRE(report.servos.size() == 4);
  for (std::uint8_t id = 1; id <= 4; ++id) {
    CHECK(rig.servo(id).torque_enabled());
    CHECK(report.servos[id - 1u].torque == 1);
    CHECK(rig.bus.feedback()[id - 1u].torque_enabled);
  }
  // The profile is RAM: written with torque on all the same.
  CHECK(dxl2::decode_u32(rig.servo(2).control_table(), xs::kProfileVelocity.address) ==
        xunits::profile_velocity_units(r.max_joint_speed_deg_s));
}

TEST_CASE("The scan reads a holding servo's own Goal Position", "[bus][holding]") {
  const RobotModel r = robot(3);
  Rig rig(r, chain_of(r));
  for (std::uint8_t id = 1; id <= 3; ++id) hold(rig.servo(id));
  // Pushed off its goal, moving back slowly (a slow profile, RAM): the goal, not where it is
  // now, is what it holds.
  const std::int32_t goal = rig.servo(2).goal_position_ticks();
  const std::uint8_t slow[4] = {1, 0, 0, 0};
  REQUIRE(rig.servo(2).write(xs::kProfileAcceleration.address, slow) == 0);
  REQUIRE(rig.servo(2).write(xs::kProfileVelocity.address, slow) == 0);
  rig.servo(2).set_present_position(goal + 400);
  const ScanReport report = rig.bus.open();
  REQUIRE(report.servos.size() == 3);
  REQUIRE(report.servos[1].goal_deg);
  CHECK(*report.servos[1].goal_deg == Approx(r.servo_to_joint_deg(1, xunits::ticks_to_deg(goal))));
  CHECK(std::abs(*report.servos[1].goal_deg - rig.bus.feedback()[1].position_deg) > 3.0);
}

TEST_CASE("Servos found with torque off are configured as before and stay off", "[bus][holding]") {
  const RobotModel r = robot(3);
  Rig rig(r, chain_of(r));
  set_mode(rig.servo(2), 4);
  const ScanReport report = rig.bus.open();
  REQUIRE(report.servos.size() == 3);
  CHECK(report.servos[1].torque == 0);
  CHECK_FALSE(report.servos[1].goal_deg);
  REQUIRE(rig.bus.configure().ok());
  CHECK(rig.servo(2).control_table()[xs::kOperatingMode.address] == 3);
  for (std::uint8_t id = 1; id <= 3; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
}

TEST_CASE("A holding servo that needs an EEPROM write is named, not switched off",
          "[bus][holding]") {
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  set_mode(rig.servo(3), 4);  // extended position: EEPROM, only with torque off
  set_mode(rig.servo(4), 4);
  for (std::uint8_t id = 1; id <= 3; ++id) hold(rig.servo(id));  // id 4 is limp
  const ScanReport report = rig.bus.open();
  CHECK(has_error(report,
                  "servo id 3 is holding with torque on and needs Operating Mode = "
                  "position: disarm first (A), then restart"));
  CHECK_FALSE(has_error(report, "servo id 4 is holding"));
  CHECK(report.blocks_arming());
  rig.bus.configure();
  CHECK(torque_off_writes(rig.wire).empty());
  for (std::uint8_t id = 1; id <= 3; ++id) CHECK(rig.servo(id).torque_enabled());
  CHECK(rig.servo(3).control_table()[xs::kOperatingMode.address] == 4);  // left as found
  CHECK(rig.servo(4).control_table()[xs::kOperatingMode.address] == 3);  // limp: fixed
  CHECK_FALSE(rig.servo(4).torque_enabled());
}

TEST_CASE("With --fix-return-delay a holding servo keeps its Return Delay Time, named",
          "[bus][holding]") {
  const RobotModel r = robot(2);
  SimBusOptions slow;
  slow.return_delay_2us = 250;
  DynamixelBusOptions fix;
  fix.fix_return_delay = true;
  Rig rig(r, SimBus::chain_config(r, slow), fix);
  hold(rig.servo(1));
  const ScanReport report = rig.bus.open();
  CHECK_THAT(findings(report), Contains("servo id 1 is holding with torque on: Return Delay Time "
                                        "stays 500 us (it needs torque off)"));
  REQUIRE(rig.bus.configure().ok());
  CHECK(torque_off_writes(rig.wire).empty());
  CHECK(rig.servo(1).torque_enabled());
  CHECK(rig.servo(1).return_delay_s() == Approx(500e-6));
  CHECK(rig.servo(2).return_delay_s() == 0.0);
}

TEST_CASE("A Bus Watchdog found set at start is left as it is", "[bus][holding]") {
  const RobotModel r = robot(2);
  Rig rig(r, chain_of(r));
  hold(rig.servo(1));
  // The longest timeout (2.54 s): a shorter one may trip during the scan's quiet broadcast
  // window, which stops the servo where it is (torque stays on) and is the loop's to clear.
  const std::uint8_t longest = 127;
  REQUIRE(rig.servo(1).write(xs::kBusWatchdog.address,
                             std::span<const std::uint8_t>(&longest, 1)) == 0);
  rig.bus.open();
  rig.bus.configure();
  CHECK(rig.servo(1).control_table()[xs::kBusWatchdog.address] == 127);
  CHECK(rig.servo(1).torque_enabled());
}
