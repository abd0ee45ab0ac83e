// The single-servo operator calls of the Dynamixel bus (servo.ping, servo.led, servo.torque,
// servo.inspect): the bytes on the wire (shared/reference/dynamixel.md's vectors where it has
// them), what the servos end up with, and the bookkeeping, against simulated servos.

#include <catch2/catch.hpp>

#include <cstring>
#include <map>
#include <optional>
#include <string>

#include "bus_wire.hpp"
#include "hex.hpp"
#include "snake/bus/dynamixel_bus.hpp"

using namespace snake;
using namespace snake::bus_test;
using Catch::Matchers::Contains;
using snake::testing::hex;

namespace {

namespace xs = dxl2::xseries;
using Bytes = std::vector<std::uint8_t>;

Bytes bytes(std::initializer_list<int> list) {
  Bytes out;
  for (int b : list) out.push_back(static_cast<std::uint8_t>(b));
  return out;
}

/// The packet as sent, with its CRC checked (the CRC itself is tested against the vectors).
Bytes checked(const Bytes& packet) {
  REQUIRE(packet.size() >= 10);
  const std::uint16_t crc =
      dxl2::crc16(std::span<const std::uint8_t>(packet.data(), packet.size() - 2));
  CHECK(packet[packet.size() - 2] == (crc & 0xFF));
  CHECK(packet[packet.size() - 1] == (crc >> 8));
  return Bytes(packet.begin(), packet.end() - 2);
}

struct Opened {
  RobotModel model;
  Rig rig;
  double t = 0.0;
  explicit Opened(std::size_t modules = 4, sim::ChainConfig chain = {})
      : model(robot(modules)),
        rig(model, chain.servos.empty() ? chain_of(model) : std::move(chain)) {
    rig.bus.open();
    REQUIRE(rig.bus.configure().ok());
    tick();
  }
  void tick() { rig.tick(t += 0.01); }
  std::size_t sent() const { return rig.wire.written.size(); }
  const Bytes& packet(std::size_t i) const { return rig.wire.written.at(i); }
};

std::map<std::string, ControlValue> by_name(const ServoDetails& d) {
  std::map<std::string, ControlValue> out;
  for (std::size_t i = 0; i < d.count; ++i) out[std::string(d.values[i].name)] = d.values[i];
  return out;
}

std::optional<BusResult> inspect(Opened& o, std::size_t module, ServoDetails& details,
                                 int* steps = nullptr) {
  std::string why;
  REQUIRE(o.rig.bus.start_inspect(module, o.t, why));
  std::optional<BusResult> r;
  int n = 0;
  while (!r && n < 20) {
    o.t += 0.01;
    o.rig.wire.now_s = std::max(o.rig.wire.now_s, o.t);
    const std::size_t before = o.sent();
    r = o.rig.bus.step_inspect(o.t, details);
    CHECK(o.sent() - before <= 1);  // one READ per step
    ++n;
  }
  if (steps != nullptr) *steps = n;
  return r;
}

}  // namespace

TEST_CASE("servo.ping sends one PING and reports model, firmware and round trip", "[bus][servo]") {
  Opened o;
  const std::size_t before = o.sent();
  PingReply reply;
  const BusResult r = o.rig.bus.ping(0, reply);
  INFO(r.message);
  REQUIRE(r.ok());
  REQUIRE(o.sent() == before + 1);
  CHECK(o.packet(before) == hex("FF FF FD 00 01 03 00 01 19 4E"));  // PING id 1
  CHECK(reply.model_number == 1020);
  CHECK(reply.firmware == 46);
  // 10 bytes out, 14 back at 1 Mbps, Return Delay Time 0: a quarter of a millisecond.
  CHECK(reply.round_trip_s > 0.0002);
  CHECK(reply.round_trip_s < 0.001);

  o.rig.wire.chain.faults().silent_ids = {3};
  const BusResult silent = o.rig.bus.ping(2, reply);
  CHECK(silent.status == BusStatus::Partial);
  CHECK(silent.message == "no reply from id 3");

  const std::size_t sent = o.sent();
  const BusResult none = o.rig.bus.ping(9, reply);
  CHECK(none.status == BusStatus::Fault);
  CHECK(none.message == "there is no module 9");
  CHECK(o.sent() == sent);  // nothing sent
  CHECK(o.rig.bus.health().connected);
}

TEST_CASE("servo.led writes address 65 of one servo and the feedback says so", "[bus][servo]") {
  Opened o;
  const std::size_t before = o.sent();
  REQUIRE(o.rig.bus.set_led(1, true).ok());
  REQUIRE(o.sent() == before + 1);
  CHECK(checked(o.packet(before)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x06, 0x00, 0x03, 0x41, 0x00, 0x01}));
  CHECK(o.rig.servo(2).control_table()[65] == 1);
  CHECK(o.rig.servo(1).control_table()[65] == 0);
  CHECK(o.rig.bus.feedback()[1].led_on);
  CHECK_FALSE(o.rig.bus.feedback()[0].led_on);
  REQUIRE(o.rig.bus.set_led(1, false).ok());
  CHECK(o.rig.servo(2).control_table()[65] == 0);
  CHECK_FALSE(o.rig.bus.feedback()[1].led_on);
  // A servo that does not acknowledge keeps the flag as it was.
  o.rig.wire.chain.faults().silent_ids = {2};
  CHECK(o.rig.bus.set_led(1, true).status == BusStatus::Partial);
  CHECK_FALSE(o.rig.bus.feedback()[1].led_on);
}

TEST_CASE("servo.torque switches one servo, goal = present first, and follows what it confirms",
          "[bus][servo]") {
  Opened o;
  REQUIRE(o.rig.bus.set_torque(true).ok());
  o.tick();

  // Off for servo 2 only: one WRITE of Torque Enable, a read-back.
  std::size_t before = o.sent();
  REQUIRE(o.rig.bus.set_servo_torque(1, false).ok());
  REQUIRE(o.sent() == before + 2);
  CHECK(checked(o.packet(before)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x06, 0x00, 0x03, 0x40, 0x00, 0x00}));
  CHECK(checked(o.packet(before + 1)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x07, 0x00, 0x02, 0x40, 0x00, 0x01, 0x00}));
  CHECK_FALSE(o.rig.servo(2).torque_enabled());
  CHECK_FALSE(o.rig.bus.feedback()[1].torque_enabled);
  for (const std::uint8_t id : {std::uint8_t{1}, std::uint8_t{3}, std::uint8_t{4}})
    CHECK(o.rig.servo(id).torque_enabled());

  // Turned by hand while limp, then on again: it holds where it is now, no lunge.
  o.rig.servo(2).set_present_position(2500);
  o.tick();
  before = o.sent();
  REQUIRE(o.rig.bus.set_servo_torque(1, true).ok());
  REQUIRE(o.sent() == before + 4);  // READ position, WRITE goal, WRITE torque, READ torque
  CHECK(checked(o.packet(before)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x07, 0x00, 0x02, 0x84, 0x00, 0x04, 0x00}));
  CHECK(checked(o.packet(before + 1)) == bytes({0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x09, 0x00, 0x03,
                                                0x74, 0x00, 0xC4, 0x09, 0x00, 0x00}));
  CHECK(checked(o.packet(before + 2)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x02, 0x06, 0x00, 0x03, 0x40, 0x00, 0x01}));
  CHECK(o.rig.servo(2).goal_position_ticks() == 2500);
  CHECK(o.rig.servo(2).torque_enabled());
  CHECK(o.rig.bus.feedback()[1].torque_enabled);

  // Torque Enable 1 to id 1 is the reference's vector.
  REQUIRE(o.rig.bus.set_servo_torque(0, false).ok());
  before = o.sent();
  REQUIRE(o.rig.bus.set_servo_torque(0, true).ok());
  CHECK(o.packet(before + 2) == hex("FF FF FD 00 01 06 00 03 40 00 01 DB 66"));
}

TEST_CASE("servo.torque on a servo in hardware error says it stays off", "[bus][servo]") {
  Opened o;
  REQUIRE(o.rig.bus.set_torque(true).ok());
  o.rig.servo(3).inject_hardware_error(static_cast<std::uint8_t>(dxl2::HardwareError::Overload));
  o.tick();
  // The firmware cut its torque (overload is in Shutdown): the flag follows at once.
  CHECK(o.rig.bus.feedback()[2].hardware_error == 0x20);
  CHECK_FALSE(o.rig.bus.feedback()[2].torque_enabled);
  CHECK(o.rig.bus.feedback()[1].torque_enabled);
  const BusResult r = o.rig.bus.set_servo_torque(2, true);
  CHECK(r.status == BusStatus::Partial);
  CHECK_THAT(r.message, Contains("torque did not come on at id 3"));
  CHECK_FALSE(o.rig.bus.feedback()[2].torque_enabled);
  CHECK_FALSE(o.rig.servo(3).torque_enabled());
}

TEST_CASE("servo.inspect reads the control table in three READs, one per step", "[bus][servo]") {
  Opened o;
  o.rig.servo(3).set_temperature_c(41.0);
  REQUIRE(o.rig.bus.set_led(2, true).ok());
  o.tick();
  const std::size_t before = o.sent();
  ServoDetails d;
  int steps = 0;
  const std::optional<BusResult> r = inspect(o, 2, d, &steps);
  REQUIRE(r);
  INFO(r->message);
  REQUIRE(r->ok());
  CHECK(steps == 3);
  REQUIRE(o.sent() == before + 3);
  // READ id 3: 0 x 12, 31 x 40, 98 x 49.
  CHECK(checked(o.packet(before)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x03, 0x07, 0x00, 0x02, 0x00, 0x00, 0x0C, 0x00}));
  CHECK(checked(o.packet(before + 1)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x03, 0x07, 0x00, 0x02, 0x1F, 0x00, 0x28, 0x00}));
  CHECK(checked(o.packet(before + 2)) ==
        bytes({0xFF, 0xFF, 0xFD, 0x00, 0x03, 0x07, 0x00, 0x02, 0x62, 0x00, 0x31, 0x00}));
  CHECK(d.ok);
  CHECK(d.module == 2);
  CHECK(d.read_at_s == o.t);
  CHECK(d.count == inspect_items().size());
  auto v = by_name(d);
  CHECK(v["Model Number"].value == 1020);
  CHECK(v["Firmware Version"].value == 46);
  CHECK(v["ID"].value == 3);
  CHECK(v["Baud Rate"].value == 1000000);
  CHECK(v["Baud Rate"].unit == "bps");
  CHECK(v["Return Delay Time"].value == 0);
  CHECK(v["Operating Mode"].value == 3);
  CHECK(v["Temperature Limit"].value == 80);
  CHECK(v["Temperature Limit"].unit == "C");
  CHECK(v["Max Voltage Limit"].value == Approx(16.0));
  CHECK(v["Min Voltage Limit"].value == Approx(9.5));
  CHECK(v["Current Limit"].value == Approx(1193 * 2.69));
  CHECK(v["Current Limit"].unit == "mA");
  CHECK(v["Max Position Limit"].value == Approx((4095 - 2048) * 360.0 / 4096));
  CHECK(v["Torque Enable"].value == 0);
  CHECK(v["LED"].value == 1);
  CHECK(v["Status Return Level"].value == 2);
  CHECK(v["Hardware Error Status"].value == 0);
  CHECK(v["Shutdown"].value == 0x34);
  CHECK(v["Present Temperature"].value == 41);
  CHECK(v["Present Input Voltage"].value == Approx(12.0));
  CHECK(v["Present Input Voltage"].unit == "V");
  CHECK(v["Present Position"].value ==
        Approx((o.rig.servo(3).present_position_ticks() - 2048) * 360.0 / 4096));
  CHECK(v["Present Position"].unit == "deg");
  CHECK(v["Bus Watchdog"].unit == "ms");
  CHECK(v["Profile Velocity"].value > 0.0);  // configure() set the profile
  CHECK(d.error[0] == '\0');
  CHECK_FALSE(o.rig.bus.step_inspect(o.t, d));  // over
}

TEST_CASE("servo.inspect of an XL430 shows Present Load and no Current Limit", "[bus][servo]") {
  const RobotModel model = robot(2);
  sim::ChainConfig chain = chain_of(model);
  for (sim::SimulatedServoConfig& s : chain.servos) s.model = "xl430-w250";
  Opened o(2, chain);
  ServoDetails d;
  const std::optional<BusResult> r = inspect(o, 1, d);
  REQUIRE(r);
  REQUIRE(r->ok());
  auto v = by_name(d);
  CHECK(v.count("Current Limit") == 0);
  CHECK(v.count("Present Current") == 0);
  REQUIRE(v.count("Present Load") == 1);
  CHECK(v["Present Load"].unit == "%");
  CHECK(v["Model Number"].value == 1060);
  CHECK(v["Temperature Limit"].value == 72);
}

TEST_CASE("servo.inspect asks a lost block again and reports a silent servo", "[bus][servo]") {
  Opened o;
  SECTION("one reply lost") {
    ServoDetails d;
    std::string why;
    REQUIRE(o.rig.bus.start_inspect(1, o.t, why));
    REQUIRE_FALSE(o.rig.bus.step_inspect(o.t, d));  // the first block
    o.rig.wire.lose_replies_to = dxl2::Instruction::Read;
    REQUIRE_FALSE(o.rig.bus.step_inspect(o.t, d));  // lost: asked again next step
    REQUIRE_FALSE(o.rig.bus.step_inspect(o.t, d));
    const std::optional<BusResult> r = o.rig.bus.step_inspect(o.t, d);
    REQUIRE(r);
    CHECK(r->ok());
    CHECK(d.ok);
    CHECK(by_name(d)["ID"].value == 2);
  }
  SECTION("a silent servo") {
    o.rig.wire.chain.faults().silent_ids = {2};
    ServoDetails d;
    const std::optional<BusResult> r = inspect(o, 1, d);
    REQUIRE(r);
    CHECK(r->status == BusStatus::Partial);
    CHECK_FALSE(d.ok);
    CHECK(d.module == 1);
    CHECK(std::string(d.error.data()) == "no reply from id 2");
    CHECK(d.count == 0);
  }
  SECTION("refused") {
    std::string why;
    CHECK_FALSE(o.rig.bus.start_inspect(4, o.t, why));
    CHECK(why == "there is no module 4");
    o.rig.wire.plugged = false;
    o.tick();
    CHECK_FALSE(o.rig.bus.start_inspect(1, o.t, why));
    CHECK(why == "the bus is not open");
  }
}

TEST_CASE("A reboot puts the LED flag back off with the servo's RAM", "[bus][servo]") {
  Opened o;
  REQUIRE(o.rig.bus.set_led(2, true).ok());
  REQUIRE(o.rig.bus.feedback()[2].led_on);
  const BusResult r = o.rig.bus.reboot(2);
  INFO(r.message);
  REQUIRE(r.ok());
  CHECK(o.rig.servo(3).control_table()[65] == 0);
  CHECK_FALSE(o.rig.bus.feedback()[2].led_on);
}
