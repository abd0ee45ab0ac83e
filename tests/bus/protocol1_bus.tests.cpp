// Protocol1Bus against simulated Protocol 1.0 servos (AX-12A, MX-28) and hand-made replies: the
// scan, configuration, arming, goals and feedback, and the faults (a silent servo, a damaged
// reply, an overload, a wrong model, wheel mode, non-finite goals).
#include "snake/bus/protocol1_bus.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "bus_wire.hpp"
#include "snake/bus/protocol1.hpp"
#include "snake/sim/servo_chain.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;

namespace {

RobotModel p1_robot(std::size_t modules = 8, const char* model = "ax-12a") {
  RobotModel r = bus_test::robot(modules);
  r.servo_model = model;
  r.protocol_version = 1.0;
  r.baud = 1000000;
  return r;
}

sim::ChainConfig p1_chain(const RobotModel& r) {
  sim::ChainConfig c = SimBus::chain_config(r, {});
  REQUIRE(c.protocol_version == 1.0);
  return c;
}

/// Simulated Protocol 1.0 servos on a virtual-time wire; every packet written is kept, and a
/// hook may replace the servos' replies to one request with hand-made bytes.
struct P1Wire {
  explicit P1Wire(sim::ChainConfig config) : chain(std::move(config)) {}
  sim::SimulatedServoChain chain;
  double now_s = 0.0;
  bool plugged = true;
  std::vector<std::vector<std::uint8_t>> written;
  /// When set and it returns bytes for a request, those arrive instead of the servos' replies.
  std::function<std::optional<std::vector<std::uint8_t>>(const std::vector<std::uint8_t>&)>
      hand_made;
  std::deque<std::pair<double, std::vector<std::uint8_t>>> injected;
  std::vector<std::uint8_t> pending;

  std::size_t count(dxl1::Instruction i) const {
    return static_cast<std::size_t>(std::count_if(
        written.begin(), written.end(),
        [&](const auto& p) { return p.size() > 4 && p[4] == static_cast<std::uint8_t>(i); }));
  }
};

class P1Transport : public Transport {
 public:
  explicit P1Transport(P1Wire& w) : w_(w) {}
  TransportStatus write(std::span<const std::uint8_t> bytes) override {
    if (!w_.plugged) return TransportStatus::Disconnected;
    w_.written.emplace_back(bytes.begin(), bytes.end());
    w_.now_s += w_.chain.wire_time_s(bytes.size());
    w_.chain.feed(bytes, w_.now_s);
    if (w_.hand_made) {
      if (auto reply = w_.hand_made(w_.written.back())) {
        while (w_.chain.pop_reply()) {
        }
        w_.injected.emplace_back(w_.now_s + w_.chain.wire_time_s(reply->size()), *reply);
      }
    }
    return TransportStatus::Ok;
  }
  TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                       std::size_t& received) override {
    received = 0;
    if (!w_.plugged) return TransportStatus::Disconnected;
    if (w_.pending.empty()) {
      const double deadline = w_.now_s + static_cast<double>(timeout.count()) * 1e-6;
      std::optional<double> next = w_.chain.next_ready_s();
      const bool injected = !w_.injected.empty() && (!next || w_.injected.front().first <= *next);
      if (injected) next = w_.injected.front().first;
      if (!next || *next > deadline) {
        w_.now_s = deadline;
        return TransportStatus::Timeout;
      }
      w_.now_s = std::max(w_.now_s, *next);
      if (injected) {
        w_.pending = w_.injected.front().second;
        w_.injected.pop_front();
      } else {
        w_.chain.pop_ready(w_.now_s, w_.pending);
      }
    }
    received = std::min(buffer.size(), w_.pending.size());
    std::copy_n(w_.pending.begin(), received, buffer.begin());
    w_.pending.erase(w_.pending.begin(),
                     w_.pending.begin() + static_cast<std::ptrdiff_t>(received));
    return TransportStatus::Ok;
  }
  void discard_input() override {
    w_.pending.clear();
    w_.chain.pop_ready(w_.now_s, w_.pending);
    w_.pending.clear();
    while (!w_.injected.empty() && w_.injected.front().first <= w_.now_s) w_.injected.pop_front();
  }
  int baud() const override { return w_.chain.baud_bps(); }
  std::string describe() const override { return "test wire"; }

 private:
  P1Wire& w_;
};

struct Rig {
  Rig(const RobotModel& r, sim::ChainConfig config, DynamixelBusOptions options = {})
      : wire(std::move(config)),
        bus(
            r,
            [this](std::string& error) -> std::unique_ptr<Transport> {
              if (!wire.plugged) {
                error = "unplugged";
                return nullptr;
              }
              return std::make_unique<P1Transport>(wire);
            },
            [this] { return wire.now_s; }, options) {}

  BusResult tick(double t) {
    wire.now_s = std::max(wire.now_s, t);
    wire.chain.advance(wire.now_s);
    return bus.read_feedback(t);
  }
  sim::SimulatedServo& servo(std::uint8_t id) { return *wire.chain.servo(id); }
  /// Servo `id`'s Protocol 1.0 item as a controller would READ it (straight to the chain).
  int p1_item(std::uint8_t id, std::uint8_t address, std::uint8_t length) {
    std::vector<std::uint8_t> tx;
    dxl1::encode_read(id, address, length, tx);
    wire.chain.feed(tx, wire.now_s);
    std::vector<std::uint8_t> rx;
    while (auto reply = wire.chain.pop_reply())
      rx.insert(rx.end(), reply->bytes.begin(), reply->bytes.end());
    dxl1::PacketParser parser;
    int value = -1;
    parser.feed(rx, [&](const dxl1::PacketView& p) {
      value = length == 1 ? p.params[0] : dxl1::decode_u16(p.params, 0);
    });
    return value;
  }

  P1Wire wire;
  Protocol1Bus bus;
};

std::vector<std::uint8_t> status(std::uint8_t id, std::uint8_t error,
                                 const std::vector<std::uint8_t>& params) {
  std::vector<std::uint8_t> out;
  REQUIRE(dxl1::encode_status(id, error, params, out));
  return out;
}

}  // namespace

TEST_CASE("P1 bus: the scan finds 8 AX-12A servos, limp, and reads every position",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot();
  Rig rig(r, p1_chain(r));
  const ScanReport report = rig.bus.open();
  INFO(bus_test::findings(report));
  CHECK(report.all_found());
  CHECK_FALSE(report.blocks_arming());
  CHECK(report.servos_found == 8);
  REQUIRE(report.servos.size() == 8);
  for (std::size_t m = 0; m < 8; ++m) CHECK(report.servos[m].torque == 0);
  CHECK_THAT(bus_test::findings(report), Contains("one READ per servo"));
  CHECK_FALSE(rig.bus.using_bulk_read());
  for (std::size_t m = 0; m < 8; ++m) {
    const ServoFeedback& f = rig.bus.feedback()[m];
    CHECK_FALSE(f.stale);
    CHECK_FALSE(f.current_sensed);
    CHECK_FALSE(f.torque_enabled);
    // The servo's mechanism angle, to within one AX unit (0.29 deg).
    const sim::SimulatedServo& s = rig.servo(static_cast<std::uint8_t>(m + 1));
    const double deg = (s.position_ticks() - 2048) * 360.0 / 4096.0;
    CHECK_THAT(f.position_deg, WithinAbs(deg, 0.3));
    CHECK_THAT(f.voltage_v, WithinAbs(12.0, 0.05));
  }
  CHECK(rig.bus.describe() == "test wire (Protocol 1.0)");
  // Per cycle: one READ of 36..43 per servo.
  const std::size_t reads = rig.wire.count(dxl1::Instruction::Read);
  CHECK(rig.tick(0.1).ok());
  CHECK(rig.wire.count(dxl1::Instruction::Read) == reads + 8);
  const auto& last = rig.wire.written.back();
  CHECK(last ==
        std::vector<std::uint8_t>{0xFF, 0xFF, 8, 4, 0x02, 36, 8,
                                  dxl1::checksum(std::vector<std::uint8_t>{8, 4, 2, 36, 8})});
}

TEST_CASE("P1 bus: configure sets Return Delay Time 0 when asked, and the Moving Speed",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(4);
  sim::ChainConfig c = p1_chain(r);
  for (auto& s : c.servos) s.return_delay_2us = 250;  // factory 500 us
  DynamixelBusOptions options;
  options.fix_return_delay = true;
  Rig rig(r, std::move(c), options);
  const ScanReport report = rig.bus.open();
  CHECK_THAT(bus_test::findings(report), Contains("setting it to 0"));
  REQUIRE(rig.bus.configure().ok());
  for (std::uint8_t id = 1; id <= 4; ++id) {
    CHECK(rig.servo(id).return_delay_s() == 0.0);
    CHECK(rig.p1_item(id, 5, 1) == 0);
    // 240 deg/s = 40 rpm = 361 units of 0.111 rpm (rounded up).
    CHECK(rig.p1_item(id, 32, 2) == 361);
  }
}

TEST_CASE("P1 bus: arming holds the present pose, torque confirmed, then goals move the servos",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot();
  Rig rig(r, p1_chain(r));
  REQUIRE_FALSE(rig.bus.open().blocks_arming());
  REQUIRE(rig.bus.configure().ok());
  std::vector<int> before;
  for (std::uint8_t id = 1; id <= 8; ++id) before.push_back(rig.p1_item(id, 36, 2));
  REQUIRE(rig.bus.set_torque(true).ok());
  for (std::uint8_t id = 1; id <= 8; ++id) {
    CHECK(rig.servo(id).torque_enabled());
    CHECK(rig.bus.feedback()[id - 1u].torque_enabled);
    CHECK(rig.p1_item(id, 30, 2) == before[id - 1u]);  // goal = present: no lunge
  }
  const std::size_t syncs = rig.wire.count(dxl1::Instruction::SyncWrite);
  std::vector<double> goals(8, 20.0);
  goals[0] = 200.0;   // beyond 150 deg: clamped to 1023
  goals[1] = -200.0;  // clamped to 0... but the joint limit is the loop's job; the bus clamps
  REQUIRE(rig.bus.write_goals(goals).ok());
  CHECK(rig.wire.count(dxl1::Instruction::SyncWrite) == syncs + 1);
  const auto& sync = rig.wire.written.back();
  CHECK(sync.size() == 7 + 8 * 3 + 1);  // header, id, LEN, INST, addr, len, 8 x (id, 2), CHK
  CHECK(sync[5] == 30);
  CHECK(sync[6] == 2);
  CHECK(dxl1::decode_u16(sync, 8) == 1023);
  CHECK(dxl1::decode_u16(sync, 11) == 0);
  CHECK(dxl1::decode_u16(sync, 14) == 512 + 68);  // 20 deg = 68.3 units
  for (int t = 1; t <= 100; ++t) REQUIRE(rig.tick(0.02 * t).ok());
  for (std::size_t m = 2; m < 8; ++m)
    CHECK_THAT(rig.bus.feedback()[m].position_deg, WithinAbs(20.0, 0.6));
  REQUIRE(rig.bus.set_torque(false).ok());
  for (std::uint8_t id = 1; id <= 8; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
}

TEST_CASE("P1 bus: a non-finite goal is refused with nothing sent", "[protocol1][bus]") {
  const RobotModel r = p1_robot(4);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  const std::size_t sent = rig.wire.written.size();
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    std::vector<double> goals(4, 0.0);
    goals[2] = bad;
    const BusResult result = rig.bus.write_goals(goals);
    CHECK(result.status == BusStatus::Fault);
    CHECK_THAT(result.message, Contains("module 2"));
  }
  CHECK(rig.wire.written.size() == sent);
}

TEST_CASE("P1 bus: a silent servo is stale with its old values and costs the others nothing",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot();
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  REQUIRE(rig.tick(0.01).ok());
  const ServoFeedback old = rig.bus.feedback()[2];
  rig.wire.chain.faults().silent_ids = {3};
  rig.servo(3).set_present_position(2400);  // moved, but nobody hears of it
  const BusResult r2 = rig.tick(0.02);
  CHECK(r2.status == BusStatus::Partial);
  const ServoFeedback& f = rig.bus.feedback()[2];
  CHECK(f.stale);
  CHECK(f.timeouts == old.timeouts + 1);
  CHECK(f.position_deg == old.position_deg);  // kept, never zeroed
  CHECK(f.voltage_v == old.voltage_v);
  for (std::size_t m = 0; m < 8; ++m) {
    if (m != 2) CHECK_FALSE(rig.bus.feedback()[m].stale);
  }
  // Arming is refused while its position is not fresh.
  const BusResult arm = rig.bus.set_torque(true);
  CHECK(arm.status == BusStatus::Partial);
  CHECK_THAT(arm.message, Contains("no fresh position from ids 3"));
  CHECK_FALSE(rig.servo(1).torque_enabled());
}

TEST_CASE("P1 bus: a checksum-damaged reply is counted and never taken for a reading",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  REQUIRE(rig.tick(0.01).ok());
  const double before = rig.bus.feedback()[0].position_deg;
  // Id 1's reply to the block READ: Present Position 1000, its checksum damaged.
  std::vector<std::uint8_t> damaged = status(1, 0, {0xE8, 0x03, 0, 0, 0, 0, 120, 30});
  damaged.back() ^= 0x01;
  rig.wire.hand_made =
      [&](const std::vector<std::uint8_t>& request) -> std::optional<std::vector<std::uint8_t>> {
    if (request[2] == 1 && request[4] == 0x02 && request[5] == 36) return damaged;
    return std::nullopt;
  };
  const std::uint64_t crc_before = rig.bus.health().crc_errors;
  CHECK(rig.tick(0.02).status == BusStatus::Partial);
  CHECK(rig.bus.feedback()[0].stale);
  CHECK(rig.bus.feedback()[0].crc_errors == 1);
  CHECK(rig.bus.feedback()[0].position_deg == before);
  CHECK(rig.bus.health().crc_errors == crc_before + 1);
  CHECK_FALSE(rig.bus.feedback()[1].stale);
  // The same reply intact is a reading: 1000 units = 142.4 deg.
  damaged.back() ^= 0x01;
  CHECK(rig.tick(0.03).ok());
  CHECK_THAT(rig.bus.feedback()[0].position_deg, WithinAbs((1000 - 512) * 300.0 / 1024.0, 1e-9));
}

TEST_CASE("P1 bus: hand-made replies: load sign-magnitude, the error byte's bits, implausible",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(1);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  std::vector<std::uint8_t> reply;
  rig.wire.hand_made =
      [&](const std::vector<std::uint8_t>& request) -> std::optional<std::vector<std::uint8_t>> {
    if (request[4] == 0x02 && request[5] == 36) return reply;
    return std::nullopt;
  };
  // Position 512, speed 100 CW, load 300 CW (bit 10), 11.1 V, 45 C, input voltage error.
  reply = status(1, dxl1::error_bit::kInputVoltage, {0x00, 0x02, 100, 0x04, 0x2C, 0x05, 111, 45});
  CHECK(rig.tick(0.01).ok());
  const ServoFeedback& f = rig.bus.feedback()[0];
  CHECK_THAT(f.position_deg, WithinAbs(0.0, 1e-12));
  CHECK_THAT(f.load_percent, WithinAbs(-30.0, 1e-9));
  CHECK_THAT(f.velocity_deg_s, WithinAbs(-100 * 0.111 * 6.0, 1e-9));
  CHECK_THAT(f.voltage_v, WithinAbs(11.1, 1e-9));
  CHECK(f.temperature_c == 45.0);
  CHECK(f.hardware_error == 0x01);
  CHECK(f.alert);
  CHECK(f.current_ma == 0.0);
  CHECK_FALSE(f.current_sensed);
  // A request error (range) is not a hardware state.
  reply = status(1, dxl1::error_bit::kRange, {0x00, 0x02, 0, 0, 0, 0, 120, 30});
  CHECK(rig.tick(0.02).ok());
  CHECK(f.hardware_error == 0);
  CHECK_FALSE(f.alert);
  // Position 1500 on an AX (0..1023): implausible, not kept.
  reply = status(1, 0, {0xDC, 0x05, 0, 0, 0, 0, 120, 30});
  rig.tick(0.03);
  CHECK(f.implausible);
  CHECK(f.stale);
  CHECK_THAT(f.position_deg, WithinAbs(0.0, 1e-12));
  CHECK(rig.bus.set_torque(true).status == BusStatus::Partial);
}

TEST_CASE("P1 bus: an overload cuts torque: the error bit reaches the feedback",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(4);
  Rig rig(r, p1_chain(r));
  REQUIRE_FALSE(rig.bus.open().blocks_arming());
  REQUIRE(rig.bus.set_torque(true).ok());
  REQUIRE(rig.bus.feedback()[1].torque_enabled);
  rig.servo(2).inject_hardware_error(0x20);  // overload: in the Alarm Shutdown, torque off
  CHECK(rig.tick(0.1).ok());
  const ServoFeedback& f = rig.bus.feedback()[1];
  CHECK(f.hardware_error == 0x20);
  CHECK(f.alert);
  CHECK_FALSE(f.torque_enabled);
  CHECK_FALSE(rig.servo(2).torque_enabled());
  CHECK(rig.bus.feedback()[0].torque_enabled);
  // Overheating too; an input voltage error alone leaves torque on.
  rig.servo(3).inject_hardware_error(0x04);
  rig.servo(4).inject_hardware_error(0x01);
  rig.tick(0.2);
  CHECK(rig.bus.feedback()[2].hardware_error == 0x04);
  CHECK_FALSE(rig.bus.feedback()[2].torque_enabled);
  CHECK(rig.bus.feedback()[3].hardware_error == 0x01);
  CHECK(rig.bus.feedback()[3].torque_enabled);
}

TEST_CASE("P1 bus: torque on again clears an overload (there is no REBOOT)", "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  REQUIRE(rig.bus.set_torque(true).ok());
  rig.servo(2).inject_hardware_error(0x20);
  rig.tick(0.1);
  REQUIRE_FALSE(rig.bus.feedback()[1].torque_enabled);
  REQUIRE(rig.bus.feedback()[1].alert);
  REQUIRE(rig.bus.set_servo_torque(1, true).ok());
  CHECK(rig.servo(2).torque_enabled());
  CHECK(rig.tick(0.2).ok());
  CHECK(rig.bus.feedback()[1].hardware_error == 0);
  CHECK_FALSE(rig.bus.feedback()[1].alert);
  CHECK(rig.bus.feedback()[1].torque_enabled);
}

TEST_CASE("P1 bus: a servo of another model is an Error finding that blocks arming",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(4);
  sim::ChainConfig c = p1_chain(r);
  c.servos[2].model = "ax-18a";
  Rig rig(r, std::move(c));
  const ScanReport report = rig.bus.open();
  CHECK(report.blocks_arming());
  CHECK(bus_test::has_error(report,
                            "servo id 3 is model 18 (ax-18a), but the robot profile says "
                            "ax-12a (model 12)"));
}

TEST_CASE("P1 bus: a missing servo and two sharing an id are Error findings", "[protocol1][bus]") {
  const RobotModel r = p1_robot(4);
  sim::ChainConfig c = p1_chain(r);
  c.servos[3].id = 2;  // two servos answer to id 2; none to id 4
  Rig rig(r, std::move(c));
  const ScanReport report = rig.bus.open();
  INFO(bus_test::findings(report));
  CHECK(report.servos_found == 2);
  CHECK(bus_test::has_error(report, "servo id 2 (module 1) gave a garbled reply"));
  CHECK(bus_test::has_error(report, "servo id 4 (module 3) did not answer"));
  CHECK(report.blocks_arming());
}

TEST_CASE("P1 bus: a servo in wheel mode is an Error finding, arming it is refused",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  std::vector<std::uint8_t> tx;
  const std::uint8_t zeros[] = {0, 0, 0, 0};
  REQUIRE(dxl1::encode_write(2, 6, zeros, tx));  // CW and CCW Angle Limit 0
  rig.wire.chain.feed(tx, 0.0);
  while (rig.wire.chain.pop_reply()) {
  }
  const ScanReport report = rig.bus.open();
  CHECK(bus_test::has_error(report, "servo id 2 is in wheel mode"));
  CHECK(rig.bus.configure().status == BusStatus::Partial);
  CHECK(rig.bus.set_torque(true).status == BusStatus::Partial);
  CHECK(rig.bus.set_servo_torque(1, true).status == BusStatus::Partial);
  CHECK_FALSE(rig.servo(2).torque_enabled());
}

TEST_CASE("P1 bus: a servo found holding is reported holding, with its goal", "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  std::vector<std::uint8_t> tx;
  const std::uint8_t goal[] = {0x58, 0x02};  // 600
  const std::uint8_t on[] = {1};
  REQUIRE(dxl1::encode_write(1, 30, goal, tx));
  REQUIRE(dxl1::encode_write(1, 24, on, tx));
  rig.wire.chain.feed(tx, 0.0);
  while (rig.wire.chain.pop_reply()) {
  }
  const ScanReport report = rig.bus.open();
  CHECK(report.holding(0));
  CHECK_FALSE(report.holding(1));
  REQUIRE(report.servos[0].goal_deg.has_value());
  CHECK_THAT(*report.servos[0].goal_deg, WithinAbs((600 - 512) * 300.0 / 1024.0, 0.3));
  CHECK(rig.bus.feedback()[0].torque_enabled);
}

TEST_CASE("P1 bus: no Bus Watchdog and no REBOOT: what the operator is told", "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  const std::size_t sent = rig.wire.written.size();
  CHECK(rig.bus.set_bus_watchdog(0.0).ok());
  const BusResult armed = rig.bus.set_bus_watchdog(0.1);
  CHECK(armed.status == BusStatus::Partial);
  CHECK_THAT(armed.message, Contains("no Bus Watchdog") && Contains("cannot stop"));
  CHECK(rig.bus.set_bus_watchdog(std::nan("")).status == BusStatus::Fault);
  CHECK(rig.bus.set_bus_watchdog(-1.0).status == BusStatus::Fault);
  std::string why;
  CHECK_FALSE(rig.bus.start_reboot(0, 0.0, why));
  CHECK_THAT(why, Contains("has no REBOOT"));
  CHECK_FALSE(rig.bus.step_reboot(0.0).has_value());
  CHECK_FALSE(rig.bus.rebooting().has_value());
  CHECK(rig.bus.reboot(1).status == BusStatus::Partial);
  CHECK(rig.wire.written.size() == sent);  // nothing sent for any of them
}

TEST_CASE("P1 bus: ping, LED and one servo's torque", "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  PingReply reply;
  REQUIRE(rig.bus.ping(1, reply).ok());
  CHECK(reply.model_number == 12);
  CHECK(reply.round_trip_s > 0.0);
  REQUIRE(rig.bus.set_led(1, true).ok());
  CHECK(rig.bus.feedback()[1].led_on);
  CHECK(rig.p1_item(2, 25, 1) == 1);
  REQUIRE(rig.bus.set_servo_torque(0, true).ok());
  CHECK(rig.servo(1).torque_enabled());
  CHECK(rig.bus.feedback()[0].torque_enabled);
  CHECK_FALSE(rig.servo(2).torque_enabled());
  CHECK(rig.bus.ping(5, reply).status == BusStatus::Fault);
}

TEST_CASE("P1 bus: MX servos are read with one BULK_READ, a silent one falls back to READs",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(4, "mx-28");
  Rig rig(r, p1_chain(r));
  const ScanReport report = rig.bus.open();
  INFO(bus_test::findings(report));
  REQUIRE(report.all_found());
  CHECK(rig.bus.using_bulk_read());
  const std::size_t bulks = rig.wire.count(dxl1::Instruction::BulkRead);
  const std::size_t reads = rig.wire.count(dxl1::Instruction::Read);
  CHECK(rig.tick(0.01).ok());
  CHECK(rig.wire.count(dxl1::Instruction::BulkRead) == bulks + 1);
  CHECK(rig.wire.count(dxl1::Instruction::Read) == reads);
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.stale);
  // Id 2 goes silent: in a BULK_READ ids 3 and 4 then wait for it forever; READs get them.
  rig.wire.chain.faults().silent_ids = {2};
  CHECK(rig.tick(0.02).status == BusStatus::Partial);
  CHECK(rig.bus.feedback()[1].stale);
  CHECK_FALSE(rig.bus.feedback()[0].stale);
  CHECK_FALSE(rig.bus.feedback()[2].stale);
  CHECK_FALSE(rig.bus.feedback()[3].stale);
  CHECK_FALSE(rig.bus.using_bulk_read());
  rig.tick(0.03);
  CHECK_FALSE(rig.bus.feedback()[3].stale);
}

TEST_CASE("P1 bus: an unplugged adapter faults, the reconnect comes back in bounded steps",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(4);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  REQUIRE(rig.bus.set_torque(true).ok());
  rig.wire.plugged = false;
  CHECK(rig.tick(0.1).status == BusStatus::Fault);
  CHECK_FALSE(rig.bus.health().connected);
  CHECK_FALSE(rig.bus.try_reconnect(0.2));
  rig.wire.plugged = true;
  bool back = false;
  int calls = 0;
  for (double t = 1.0; !back && calls < 200; t += 0.01, ++calls) back = rig.bus.try_reconnect(t);
  CHECK(back);
  CHECK(calls < 60);
  CHECK(rig.bus.health().connected);
  CHECK(rig.bus.health().reconnects == 1);
  CHECK(rig.bus.last_scan().servos_found == 4);
  for (std::uint8_t id = 1; id <= 4; ++id) CHECK_FALSE(rig.servo(id).torque_enabled());
  for (const ServoFeedback& f : rig.bus.feedback()) CHECK_FALSE(f.torque_enabled);
}

TEST_CASE("P1 bus: the dry run of a Protocol 1.0 robot runs a Protocol1Bus", "[protocol1][bus]") {
  const RobotModel r = p1_robot(8);
  SimBusOptions options;
  options.locomotion = false;
  SimBus sim(r, options);
  REQUIRE(sim.protocol1() != nullptr);
  CHECK_THROWS_AS(sim.dynamixel(), std::logic_error);
  REQUIRE_FALSE(sim.open().blocks_arming());
  REQUIRE(sim.configure().ok());
  REQUIRE(sim.set_torque(true).ok());
  std::vector<double> goals(8, -10.0);
  for (int t = 1; t <= 100; ++t) {
    REQUIRE(sim.write_goals(goals).ok());
    REQUIRE(sim.read_feedback(0.01 * t).ok());
  }
  for (const ServoFeedback& f : sim.feedback()) {
    CHECK(f.torque_enabled);
    CHECK_THAT(f.position_deg, WithinAbs(-10.0, 0.6));
  }
  CHECK(sim.chain().protocol_version() == 1.0);
  CHECK(sim.chain().protocol1_model(0)->name == "ax-12a");
}

TEST_CASE("P1 bus: servo.inspect lists the Protocol 1.0 table in the program's units",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot(2);
  Rig rig(r, p1_chain(r));
  rig.bus.open();
  std::string why;
  CHECK_FALSE(rig.bus.start_inspect(7, 0.0, why));
  CHECK_THAT(why, Contains("no module 7"));
  REQUIRE(rig.bus.start_inspect(1, 0.0, why));
  ServoDetails details;
  std::optional<BusResult> done;
  for (int step = 0; step < 5 && !done; ++step) done = rig.bus.step_inspect(0.5, details);
  REQUIRE(done.has_value());
  REQUIRE(done->ok());
  CHECK(details.ok);
  CHECK(details.module == 1);
  auto value = [&](std::string_view name) {
    for (std::size_t i = 0; i < details.count; ++i) {
      if (details.values[i].name == name) return details.values[i].value;
    }
    FAIL("no " << name);
    return 0.0;
  };
  CHECK(value("Model Number") == 12.0);
  CHECK(value("ID") == 2.0);
  CHECK(value("Baud Rate") == 1000000.0);
  CHECK_THAT(value("CW Angle Limit"), WithinAbs(-150.0, 1e-9));
  CHECK_THAT(value("CCW Angle Limit"), WithinAbs(1023 * 300.0 / 1024.0 - 150.0, 1e-9));
  CHECK(value("Temperature Limit") == 70.0);
  CHECK(value("Alarm Shutdown") == 36.0);
  CHECK_THAT(value("Present Voltage"), WithinAbs(12.0, 1e-9));
  CHECK_THAT(value("Present Position"), WithinAbs(rig.bus.feedback()[1].position_deg, 0.3));
  CHECK(details.count == 22);
}

TEST_CASE("P1 bus: no two reads of one servo's scan have replies of one length",
          "[protocol1][bus][late]") {
  // A reply that comes after its read was asked again can arrive during a later read of the same
  // servo; Protocol 1.0 replies carry no address, so only their length tells them apart. With two
  // 1-byte reads (Return Delay Time, factory 250, then Torque Enable) a late one made a limp
  // servo "found holding". Every read of the scan must differ in length from every other.
  const RobotModel r = p1_robot();
  Rig rig(r, p1_chain(r));
  REQUIRE(rig.bus.open().all_found());
  std::vector<int> lengths;
  for (const std::vector<std::uint8_t>& p : rig.wire.written) {
    // READ to id 3: FF FF id LEN 02 address length CHK.
    if (p.size() == 8 && p[2] == 3 && p[4] == static_cast<std::uint8_t>(dxl1::Instruction::Read)) {
      lengths.push_back(p[6]);
    }
  }
  INFO("reply lengths of servo 3's scan reads");
  for (int l : lengths) INFO(l);
  REQUIRE(lengths.size() >= 3);
  std::vector<int> sorted = lengths;
  std::sort(sorted.begin(), sorted.end());
  CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
}

TEST_CASE("P1 bus: the health counts the bytes sent and received as the 2.0 bus does",
          "[protocol1][bus]") {
  const RobotModel r = p1_robot();
  Rig rig(r, p1_chain(r));
  REQUIRE(rig.bus.open().all_found());
  const BusHealth before = rig.bus.health();
  CHECK(before.bytes_sent > 0);
  CHECK(before.bytes_received > 0);
  rig.tick(rig.wire.now_s + 0.01);
  const BusHealth after = rig.bus.health();
  // One READ of 36..43 per servo (8 bytes each) and its reply (6 + 8 each).
  CHECK(after.bytes_sent - before.bytes_sent == 8u * 8u);
  CHECK(after.bytes_received - before.bytes_received == 8u * 14u);
}
