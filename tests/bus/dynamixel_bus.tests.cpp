// The Dynamixel bus end to end against simulated servos: real protocol bytes through a loopback,
// with virtual time, so each failure of the servo rows of safety.md is reproducible.

#include "snake/bus/dynamixel_bus.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "bus_wire.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using namespace snake::bus_test;
using Catch::Matchers::Contains;

namespace {

/// Runs the bus for `seconds` of simulated time at 100 Hz, writing `goals` every tick.
void run(SimBus& bus, double& t, double seconds, const std::vector<double>& goals) {
  for (int tick = 0; tick < static_cast<int>(seconds * 100); ++tick) {
    t += 0.01;
    bus.read_feedback(t);
    bus.write_goals(goals);
  }
}

}  // namespace

TEST_CASE("The scan finds every servo of the profile", "[bus]") {
  const RobotModel r = robot();
  SimBus bus(r);
  const ScanReport report = bus.open();
  CHECK(report.servos_found == 16);
  CHECK(report.all_found());
  CHECK_THAT(findings(report), Contains("found 16 of 16 servos"));
  CHECK(bus.dynamixel().using_fast_sync_read());
  CHECK(bus.health().connected);
}

TEST_CASE("A missing servo is named by id and module", "[bus]") {
  const RobotModel r = robot();
  SimBusOptions options;
  options.faults.silent_ids = {9};
  SimBus bus(r, options);
  const ScanReport report = bus.open();
  CHECK(report.servos_found == 15);
  CHECK_THAT(findings(report), Contains("servo id 9 (module 8) did not answer"));
}

TEST_CASE("Unexpected and duplicate ids are reported", "[bus]") {
  const RobotModel r = robot(4);
  sim::ChainConfig chain = SimBus::chain_config(r, {});
  sim::SimulatedServoConfig extra = chain.servos[0];
  extra.id = 20;
  chain.servos.push_back(extra);
  extra.id = 3;
  chain.servos.push_back(extra);
  SimBus bus(r, chain);
  const std::string text = findings(bus.open());
  CHECK_THAT(text, Contains("servo id 20 answered but is not in the robot profile"));
  CHECK_THAT(text, Contains("servo id 3 answered 2 times: two servos share this id"));
}

TEST_CASE("A servo of another model than the profile's is an error", "[bus]") {
  const RobotModel r = robot(2);
  sim::ChainConfig chain = SimBus::chain_config(r, {});
  chain.servos[1].model = "xl430-w250";
  SimBus bus(r, chain);
  CHECK_THAT(findings(bus.open()),
             Contains("servo id 2 is model 1060, but the robot profile says xm430-w350"));
}

TEST_CASE("A slow Return Delay Time is reported and fixed only when asked", "[bus]") {
  const RobotModel r = robot(3);
  SimBusOptions options;
  options.return_delay_2us = 250;
  {
    SimBus bus(r, SimBus::chain_config(r, options));
    CHECK_THAT(findings(bus.open()), Contains("Return Delay Time is 500 us on ids 1, 2, 3") &&
                                         Contains("--fix-return-delay"));
    REQUIRE(bus.configure().ok());
    CHECK(bus.chain().servo(1)->return_delay_s() == Approx(500e-6));
  }
  DynamixelBusOptions fix;
  fix.fix_return_delay = true;
  SimBus bus(r, SimBus::chain_config(r, options), fix);
  CHECK_THAT(findings(bus.open()), Contains("setting it to 0"));
  REQUIRE(bus.configure().ok());
  for (std::uint8_t id = 1; id <= 3; ++id) CHECK(bus.chain().servo(id)->return_delay_s() == 0.0);
}

TEST_CASE("Configure sets position mode and the profile from the robot", "[bus]") {
  RobotModel r = robot(2);
  r.max_joint_speed_deg_s = 137.4;     // 100 units of 0.229 rpm
  r.max_joint_accel_deg_s2 = 2145.77;  // 100 units of 214.577 rev/min^2
  SimBus bus(r);
  bus.open();
  REQUIRE(bus.configure().ok());
  const auto table = bus.chain().servo(2)->control_table();
  CHECK(table[11] == 3);
  CHECK(dxl2::decode_u32(table, 112) == 100);
  CHECK(dxl2::decode_u32(table, 108) == 100);
}

TEST_CASE("Arming holds the present pose and goals then move the servos", "[bus]") {
  RobotModel r = robot(4);
  r.modules[1].zero_offset_deg = 10.0;
  r.modules[1].direction = -1;
  SimBus bus(r);
  bus.open();
  bus.configure();
  double t = 0.0;
  bus.read_feedback(t);
  REQUIRE(bus.set_torque(true).ok());
  for (std::uint8_t id = 1; id <= 4; ++id) {
    const sim::SimulatedServo& s = *bus.chain().servo(id);
    CHECK(s.torque_enabled());
    CHECK(s.goal_position_ticks() == s.present_position_ticks());  // no lunge
  }
  const std::vector<double> goals{20.0, 30.0, -15.0, 0.0};
  run(bus, t, 2.0, goals);
  for (std::size_t n = 0; n < 4; ++n) {
    CHECK(bus.feedback()[n].position_deg == Approx(goals[n]).margin(0.5));
    CHECK_FALSE(bus.feedback()[n].stale);
  }
  // Joint 30 deg on module 1 is servo angle 10 - 30 = -20 deg.
  CHECK(bus.chain().servo(2)->goal_position_ticks() ==
        static_cast<std::int32_t>(xunits::goal_ticks(-20.0)));
  CHECK(bus.feedback()[0].voltage_v == Approx(12.0).margin(0.2));
  CHECK(bus.feedback()[0].temperature_c >= 20.0);
}

TEST_CASE("Servos without FAST_SYNC_READ are read with SYNC_READ", "[bus]") {
  const RobotModel r = robot(4);
  sim::ChainConfig chain = SimBus::chain_config(r, {});
  chain.servos[2].firmware_version = 44;
  SimBus bus(r, chain);
  CHECK_THAT(findings(bus.open()), Contains("using SYNC_READ"));
  CHECK_FALSE(bus.dynamixel().using_fast_sync_read());
  CHECK(bus.read_feedback(0.01).ok());
  for (const ServoFeedback& f : bus.feedback()) CHECK_FALSE(f.stale);
}

TEST_CASE("One silent servo turns stale and keeps its last values while the others update",
          "[bus]") {
  const RobotModel r = robot(4);
  SimBus bus(r);
  bus.open();
  bus.configure();
  double t = 0.0;
  bus.read_feedback(t);
  REQUIRE(bus.set_torque(true).ok());
  run(bus, t, 0.5, {10, 10, 10, 10});
  const double before = bus.feedback()[2].position_deg;
  REQUIRE(before == Approx(10.0).margin(1.0));
  bus.chain().faults().silent_ids = {3};
  run(bus, t, 1.0, {-10, -10, -10, -10});
  const ServoFeedback& silent = bus.feedback()[2];
  CHECK(silent.stale);
  CHECK(silent.position_deg == before);  // kept, never zeroed
  CHECK(silent.timeouts >= 99);
  CHECK(silent.last_ok_s < t - 0.9);
  for (std::size_t n : {0u, 1u, 3u}) {
    CHECK_FALSE(bus.feedback()[n].stale);
    CHECK(bus.feedback()[n].position_deg == Approx(-10.0).margin(1.0));
  }
}

TEST_CASE("Arming is refused while a servo's position is unknown", "[bus]") {
  const RobotModel r = robot(4);
  SimBus bus(r);
  bus.open();
  bus.chain().faults().silent_ids = {2};
  const BusResult armed = bus.set_torque(true);
  CHECK(armed.status == BusStatus::Partial);
  CHECK_THAT(armed.message, Contains("no fresh position from ids 2"));
  CHECK_FALSE(bus.chain().servo(1)->torque_enabled());
}

TEST_CASE("Corrupted replies are counted and never taken for readings", "[bus]") {
  const RobotModel r = robot(8);
  SimBusOptions options;
  options.faults.corrupt_probability = 0.3;
  SimBus bus(r, options);
  bus.open();
  double t = 0.0;
  int complete = 0;
  for (int tick = 0; tick < 200; ++tick) {
    t += 0.01;
    complete += bus.read_feedback(t).ok() ? 1 : 0;
    for (const ServoFeedback& f : bus.feedback()) {
      if (!f.stale) CHECK(std::abs(f.position_deg) < 10.0);  // the seeded start pose
    }
  }
  CHECK(bus.health().crc_errors > 20);
  CHECK(complete > 0);
}

TEST_CASE("An overheating servo shows its decoded error within a cycle and reboot clears it",
          "[bus]") {
  const RobotModel r = robot(4);
  SimBus bus(r);
  bus.open();
  bus.configure();
  double t = 0.0;
  bus.read_feedback(t);
  REQUIRE(bus.set_torque(true).ok());
  bus.chain().servo(3)->set_temperature_c(85.0);  // past the firmware's 80 C
  t += 0.01;
  bus.read_feedback(t);
  const ServoFeedback& hot = bus.feedback()[2];
  CHECK(hot.alert);
  CHECK((hot.hardware_error & static_cast<std::uint8_t>(dxl2::HardwareError::Overheating)) != 0);
  CHECK_FALSE(bus.chain().servo(3)->torque_enabled());  // the firmware cut it
  CHECK_FALSE(bus.feedback()[1].alert);

  bus.chain().servo(3)->set_temperature_c(40.0);
  REQUIRE(bus.reboot(2).ok());
  const sim::SimulatedServo& s = *bus.chain().servo(3);
  CHECK(s.hardware_error_status() == 0);
  CHECK_FALSE(s.torque_enabled());
  CHECK(s.goal_position_ticks() == s.present_position_ticks());
  CHECK(dxl2::decode_u32(s.control_table(), 112) != 0);  // profile re-applied
  t = bus.now_s() + 0.01;
  bus.read_feedback(t);
  CHECK_FALSE(bus.feedback()[2].alert);
  CHECK(bus.feedback()[2].hardware_error == 0);
}

TEST_CASE("An unplugged adapter is a fault at once and the bus comes back when re-plugged",
          "[bus]") {
  const RobotModel r = robot(4);
  SimBus bus(r);
  bus.open();
  double t = 0.0;
  REQUIRE(bus.read_feedback(t).ok());
  bus.set_plugged_in(false);
  t += 0.01;
  const BusResult read = bus.read_feedback(t);
  CHECK(read.status == BusStatus::Fault);
  CHECK_FALSE(bus.health().connected);
  CHECK(bus.health().faults == 1);
  for (const ServoFeedback& f : bus.feedback()) CHECK(f.stale);
  CHECK(bus.write_goals(std::vector<double>(4, 0.0)).status == BusStatus::Fault);
  CHECK_FALSE(bus.try_reconnect(t + 1.0));  // still unplugged
  bus.set_plugged_in(true);
  CHECK_FALSE(bus.try_reconnect(t + 1.1));  // retries are spaced out
  // Then a bounded step per call (see the reconnect test below): it is back within a few dozen.
  bool back = false;
  for (int call = 0; call < 100 && !back; ++call) back = bus.try_reconnect(t + 2.0 + call * 0.01);
  CHECK(back);
  CHECK(bus.health().connected);
  CHECK(bus.health().reconnects == 1);
  CHECK(bus.read_feedback(bus.now_s() + 0.01).ok());
}

TEST_CASE("The wire time of one cycle matches the packet sizes", "[bus]") {
  const RobotModel r = robot(16);
  SimBus bus(r);
  bus.open();
  // 94 (SYNC_WRITE) + 30 (FAST_SYNC_READ) + 8 + 16 x 25 (its reply) = 532 bytes at 10 us.
  CHECK(bus.dynamixel().wire_time_per_cycle_s() == Approx(5.32e-3));
}

// ---- Defect 7: rejected packets never count as replies -----------------------------------------

TEST_CASE("A late reply during FAST_SYNC_READ is discarded and costs no servo its reading",
          "[bus][late]") {
  const RobotModel r = robot(16);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  double t = 0.0;
  REQUIRE(rig.tick(t += 0.01).ok());
  REQUIRE(rig.bus.using_fast_sync_read());
  const std::size_t sync_reads = rig.wire.count(dxl2::Instruction::SyncRead);

  rig.wire.late_after = dxl2::Instruction::FastSyncRead;
  rig.wire.late = block_status(16);  // the previous cycle's reply of the last servo, late
  const BusResult read = rig.tick(t += 0.01);
  CHECK(read.ok());
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.stale);
  CHECK(rig.bus.health().stray_replies >= 1);
  for (int cycle = 0; cycle < 10; ++cycle) CHECK(rig.tick(t += 0.01).ok());
  // No SYNC_READ fallback: the FAST reply was there all along.
  CHECK(rig.wire.count(dxl2::Instruction::SyncRead) == sync_reads);
  CHECK(rig.bus.using_fast_sync_read());
}

TEST_CASE("A late reply during SYNC_READ does not make the last servo stale", "[bus][late]") {
  const RobotModel r = robot(16);
  Rig rig(r, chain_of(r, 44));  // no FAST support: SYNC_READ every cycle
  rig.bus.open();
  double t = 0.0;
  REQUIRE(rig.tick(t += 0.01).ok());
  rig.wire.late_after = dxl2::Instruction::SyncRead;
  rig.wire.late = block_status(1);
  CHECK(rig.tick(t += 0.01).ok());
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.stale);
  CHECK(rig.bus.feedback()[15].timeouts == 0);
}

TEST_CASE("The FAST read comes back the cycle after a genuinely lost reply", "[bus][late]") {
  const RobotModel r = robot(16);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  double t = 0.0;
  REQUIRE(rig.tick(t += 0.01).ok());
  const std::size_t sync_reads = rig.wire.count(dxl2::Instruction::SyncRead);
  rig.wire.lose_replies_to = dxl2::Instruction::FastSyncRead;
  // The lost FAST reply is made up for by a SYNC_READ in the same cycle: nobody goes stale.
  CHECK(rig.tick(t += 0.01).ok());
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.stale);
  CHECK(rig.wire.count(dxl2::Instruction::SyncRead) == sync_reads + 1);
  for (int cycle = 0; cycle < 10; ++cycle) CHECK(rig.tick(t += 0.01).ok());
  CHECK(rig.wire.count(dxl2::Instruction::SyncRead) == sync_reads + 1);
  CHECK(rig.bus.using_fast_sync_read());
}

TEST_CASE("One late PING reply in the scan is not taken for a duplicated id", "[bus][late]") {
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  // Servo 3's reply to a PING of the scan, so late that it arrives in the broadcast PING's window.
  const std::vector<std::uint8_t> params{0xFC, 0x03, 46};  // model 1020, firmware 46
  REQUIRE(dxl2::encode_status(3, 0, params, rig.wire.late));
  rig.wire.late_after = dxl2::Instruction::Ping;
  rig.wire.late_after_id = dxl2::kBroadcastId;
  const ScanReport report = rig.bus.open();
  CHECK_THAT(findings(report), !Contains("answered 2 times"));
  // Id 3 seemed to answer twice, so the broadcast PING was asked again, and it answered once.
  const auto broadcasts = std::count_if(rig.wire.written.begin(), rig.wire.written.end(),
                                        [](const std::vector<std::uint8_t>& p) {
                                          return p[4] == dxl2::kBroadcastId && p[7] == 0x01;
                                        });
  CHECK(broadcasts == 2);
  CHECK_FALSE(report.blocks_arming());
}

// ---- Defect 6: findings that make holding the pose unsafe block arming ------------------------

TEST_CASE("A servo whose replies come late at start-up is asked again patiently, not missed",
          "[bus][scan]") {
  // On a loaded machine (or behind a USB adapter's latency) a reply can come tens of
  // milliseconds late: three quick PINGs are not enough to call a servo missing, which would
  // block arming for the whole run.
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  rig.wire.reply_lag_s = 0.02;
  rig.wire.lagged_replies = 3;
  const ScanReport scan = rig.bus.open();
  CHECK(scan.all_found());
  CHECK_FALSE(scan.blocks_arming());
  for (const ScanReport::Finding& f : scan.findings)
    CHECK_THAT(f.message, !Contains("did not answer"));
}

TEST_CASE("A wrong model, a duplicated id and a missing servo are Errors that block arming",
          "[bus][scan]") {
  const RobotModel r = robot(4);
  SECTION("wrong model") {
    sim::ChainConfig config = chain_of(r);
    config.servos[1].model = "xl430-w250";
    Rig rig(r, config);
    rig.bus.open();
    CHECK(has_error(rig.bus.last_scan(), "servo id 2 is model 1060"));
    CHECK(rig.bus.last_scan().blocks_arming());
  }
  SECTION("duplicated id") {
    sim::ChainConfig config = chain_of(r);
    sim::SimulatedServoConfig twin = config.servos[2];
    config.servos.push_back(twin);
    Rig rig(r, config);
    rig.bus.open();
    CHECK(has_error(rig.bus.last_scan(), "servo id 3 answered 2 times"));
    CHECK(rig.bus.last_scan().blocks_arming());
  }
  SECTION("missing") {
    sim::ChainConfig config = chain_of(r);
    config.faults.silent_ids = {4};
    Rig rig(r, config);
    rig.bus.open();
    CHECK(has_error(rig.bus.last_scan(), "servo id 4 (module 3) did not answer"));
    CHECK(rig.bus.last_scan().blocks_arming());
  }
  SECTION("all well") {
    Rig rig(r, chain_of(r));
    const ScanReport report = rig.bus.open();
    CHECK(rig.bus.last_scan().findings.size() == report.findings.size());
    CHECK_FALSE(rig.bus.last_scan().blocks_arming());
  }
}

TEST_CASE("A present position outside one turn is a scan Error and torque stays off",
          "[bus][scan]") {
  const RobotModel r = robot(4);
  // 0x00FDFFFF is sent as FF FF FD 00: stuffed in READ and SYNC_READ replies, not in FAST ones.
  const auto firmware = static_cast<std::uint8_t>(GENERATE(46, 44));
  INFO("firmware " << int(firmware));
  Rig rig(r, chain_of(r, firmware));
  rig.servo(2).set_present_position(0x00FDFFFF);
  const ScanReport report = rig.bus.open();
  // Decoded exactly (the codec unstuffed what was stuffed), and refused.
  CHECK(has_error(report, "servo id 2 (module 1) reports present position 16646143 ticks"));
  CHECK(report.blocks_arming());
  CHECK(rig.bus.feedback()[1].implausible);
  CHECK_FALSE(rig.bus.feedback()[0].implausible);
  rig.bus.configure();
  const BusResult armed = rig.bus.set_torque(true);
  CHECK(armed.status == BusStatus::Partial);
  CHECK_THAT(armed.message, Contains("implausible position from ids 2"));
  for (std::uint8_t id = 1; id <= 4; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
}

TEST_CASE("An impossible reading in a cycle is never a position, and the next good one clears it",
          "[bus][scan]") {
  const RobotModel r = robot(4);
  Rig rig(r, chain_of(r));
  rig.bus.open();
  double t = 0.0;
  REQUIRE(rig.tick(t += 0.01).ok());
  const double before = rig.bus.feedback()[2].position_deg;
  const double before_s = rig.bus.feedback()[2].last_ok_s;
  rig.servo(3).set_present_position(-70000);
  rig.tick(t += 0.01);
  const ServoFeedback& f = rig.bus.feedback()[2];
  CHECK(f.implausible);
  CHECK(f.stale);
  CHECK(f.position_deg == before);  // the last good one, never the impossible one
  CHECK(f.last_ok_s == before_s);
  CHECK_FALSE(rig.bus.feedback()[1].implausible);
  rig.servo(3).set_present_position(2100);
  rig.tick(t += 0.01);
  CHECK_FALSE(f.implausible);
  CHECK_FALSE(f.stale);
  CHECK(f.position_deg == Approx(xunits::ticks_to_deg(2100)));
}

// ---- Defect 5: one clock ----------------------------------------------------------------------

TEST_CASE("Readings carry the caller's time even when the bus clock is offset", "[bus][clock]") {
  const RobotModel r = robot(4);
  // The bus's own clock runs 1000 s ahead of the caller's (started at another moment).
  Rig rig(r, chain_of(r), {}, 1000.0);
  rig.bus.open();
  rig.bus.configure();
  double t = 0.0;
  rig.tick(t += 0.01);
  REQUIRE(rig.bus.set_torque(true).ok());  // reads every servo again inside
  for (const ServoFeedback& f : rig.bus.feedback()) {
    CHECK(f.last_ok_s <= t);  // never in the caller's future: no negative age
    CHECK(f.last_ok_s >= 0.0);
  }
  // A reconnect's first reading too.
  rig.wire.plugged = false;
  CHECK(rig.tick(t += 0.01).status == BusStatus::Fault);
  rig.wire.plugged = true;
  bool back = false;
  for (int call = 0; call < 200 && !back; ++call) {
    t += 0.01;
    rig.wire.now_s = std::max(rig.wire.now_s, t);
    back = rig.bus.try_reconnect(t);
  }
  REQUIRE(back);
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK(f.last_ok_s <= t);
}
