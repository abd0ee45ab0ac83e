// Compact feedback and one write per cycle (issue 13): the Indirect Address mapping at start-up,
// what each cycle reads, the fall-backs to 126..146 and the goals sent with the read request.
// Against simulated servos through the real codec and a loopback, on virtual time.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include "bus_wire.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using namespace snake::bus_test;
using Catch::Matchers::Contains;

namespace {

/// Bytes of one FAST_SYNC_READ reply of `length` data bytes from `servos` servos.
std::uint64_t fast_reply_bytes(std::size_t servos, std::size_t length) {
  return 8 + servos * (length + 4);
}

/// A bus opened and configured on 16 simulated servos.
struct Configured {
  RobotModel r = robot(16);
  SimBus bus;
  double t = 0.0;
  explicit Configured(SimBusOptions options = {}, DynamixelBusOptions bus_options = {})
      : bus(r, SimBus::chain_config(r, options), bus_options) {
    REQUIRE(bus.open().all_found());
    REQUIRE(bus.configure().ok());
  }
  /// One read_feedback() 10 ms on; the bytes it received.
  std::uint64_t read() {
    const std::uint64_t before = bus.health().bytes_received;
    t += 0.01;
    bus.read_feedback(t);
    return bus.health().bytes_received - before;
  }
  double servo_joint_deg(std::size_t module) {
    const int id = r.modules[module].servo_id;
    const double servo_deg = xunits::ticks_to_deg(
        bus.chain().servo(static_cast<std::uint8_t>(id))->present_position_ticks());
    return r.servo_to_joint_deg(module, servo_deg);
  }
};

}  // namespace

TEST_CASE("Configure maps the compact feedback: a cycle reads 8 bytes per servo, not 21",
          "[bus][compact]") {
  Configured c;
  REQUIRE(c.bus.dynamixel().using_compact_feedback());
  CHECK_THAT(c.bus.feedback_plan(), Contains("FAST_SYNC_READ of 8 bytes per servo"));
  // 94 (SYNC_WRITE) + 30 (FAST_SYNC_READ) + 8 + 16 x 12 (its reply) = 324 bytes at 10 us.
  CHECK(c.bus.dynamixel().wire_time_per_cycle_s() == Approx(3.24e-3));
  // The first read after the mapping takes the slow items too; the next ones only the fast.
  CHECK(c.read() == fast_reply_bytes(16, 14));
  CHECK(c.read() == fast_reply_bytes(16, 8));
  CHECK(c.read() == fast_reply_bytes(16, 8));
  for (std::size_t m = 0; m < 16; ++m) {
    const ServoFeedback& f = c.bus.feedback()[m];
    CHECK_FALSE(f.stale);
    CHECK(f.position_deg == Approx(c.servo_joint_deg(m)).margin(1e-9));
    CHECK(f.voltage_v == Approx(12.0).margin(0.2));
    CHECK(f.temperature_c > 20.0);
  }
}

TEST_CASE("The slow items come every 0.1 s while position and current come every cycle",
          "[bus][compact]") {
  Configured c;
  c.read();  // the full read after configure
  c.bus.chain().servo(4)->set_temperature_c(55.0);
  std::vector<std::uint64_t> sizes;
  bool seen_hot = false;
  int cycles_until_hot = 0;
  for (int i = 0; i < 15; ++i) {
    sizes.push_back(c.read());
    if (!seen_hot) ++cycles_until_hot;
    seen_hot = seen_hot || c.bus.feedback()[3].temperature_c > 54.0;
    CHECK(c.bus.feedback()[3].position_deg == Approx(c.servo_joint_deg(3)).margin(1e-9));
  }
  CHECK(seen_hot);
  CHECK(cycles_until_hot >= 9);   // not before the slow period
  CHECK(cycles_until_hot <= 11);  // and not much after it
  const auto full = std::count(sizes.begin(), sizes.end(), fast_reply_bytes(16, 14));
  const auto fast = std::count(sizes.begin(), sizes.end(), fast_reply_bytes(16, 8));
  CHECK(full >= 1);
  CHECK(full <= 2);
  CHECK(fast + full == 15);
}

TEST_CASE("A servo that maps its Indirect Address elsewhere is refused: cycles read 126..146",
          "[bus][compact]") {
  SimBusOptions options;
  options.faults.mismapped_ids = {5};
  Configured c(options);
  CHECK_FALSE(c.bus.dynamixel().using_compact_feedback());
  CHECK_THAT(c.bus.feedback_plan(), Contains("126..146"));
  CHECK_THAT(c.bus.feedback_plan(), Contains("id 5: its Indirect Address 1..14 read back"));
  CHECK(c.read() == fast_reply_bytes(16, 21));
  for (std::size_t m = 0; m < 16; ++m) {
    CHECK(c.bus.feedback()[m].position_deg == Approx(c.servo_joint_deg(m)).margin(1e-9));
  }
}

TEST_CASE("Compact feedback switched off reads 126..146, as the vendor SDK's examples do",
          "[bus][compact]") {
  DynamixelBusOptions options;
  options.compact_feedback = false;
  Configured c({}, options);
  CHECK_FALSE(c.bus.dynamixel().using_compact_feedback());
  CHECK(c.bus.dynamixel().wire_time_per_cycle_s() == Approx(5.32e-3));
  CHECK(c.read() == fast_reply_bytes(16, 21));
  CHECK(c.read() == fast_reply_bytes(16, 21));
}

TEST_CASE("A servo that rebooted on its own is never read as zeros, the bus goes back to 126..146",
          "[bus][compact]") {
  Configured c;
  for (int i = 0; i < 5; ++i) c.read();
  const double before = c.bus.feedback()[6].position_deg;
  const double zero_ticks_deg = c.r.servo_to_joint_deg(6, xunits::ticks_to_deg(0));
  c.bus.chain().servo(7)->reboot();  // a brown-out: RAM (and the mapping) back to defaults
  bool stale_seen = false;
  for (int i = 0; i < 100; ++i) {
    c.read();
    const ServoFeedback& f = c.bus.feedback()[6];
    stale_seen = stale_seen || f.stale;
    CHECK(std::abs(f.position_deg - zero_ticks_deg) > 1.0);
  }
  CHECK(stale_seen);
  CHECK_FALSE(c.bus.dynamixel().using_compact_feedback());
  CHECK_THAT(c.bus.feedback_plan(), Contains("id 7: its Indirect Data read as zeros"));
  CHECK(c.bus.health().layout_changes >= 2);  // on at configure, off now
  const ServoFeedback& back = c.bus.feedback()[6];
  CHECK_FALSE(back.stale);
  CHECK_FALSE(back.implausible);
  CHECK(back.position_deg == Approx(before).margin(0.5));
}

TEST_CASE("A reboot from the console sets the mapping up again and keeps the compact layout",
          "[bus][compact]") {
  Configured c;
  c.read();
  REQUIRE(c.bus.reboot(2).ok());
  CHECK(c.bus.dynamixel().using_compact_feedback());
  for (int i = 0; i < 3; ++i) c.read();
  CHECK_FALSE(c.bus.feedback()[2].stale);
  CHECK(c.bus.feedback()[2].position_deg == Approx(c.servo_joint_deg(2)).margin(1e-9));
}

TEST_CASE("cycle() sends the goals and the read request in one write, and the goals arrive",
          "[bus][compact]") {
  for (const bool one_write : {true, false}) {
    DYNAMIC_SECTION("one write per cycle: " << one_write) {
      DynamixelBusOptions options;
      options.one_write_per_cycle = one_write;
      Configured c({}, options);
      REQUIRE(c.bus.set_torque(true).ok());
      std::vector<double> goals(16, 0.0);
      goals[4] = 20.0;
      std::uint64_t transactions = 0;
      for (int i = 0; i < 100; ++i) {
        const std::uint64_t before = c.bus.health().transactions;
        c.t += 0.01;
        const CycleResult r = c.bus.cycle(goals, c.t);
        REQUIRE(r.write);
        CHECK(r.write->ok());
        CHECK(r.read.ok());
        transactions = c.bus.health().transactions - before;
      }
      CHECK(transactions == (one_write ? 1u : 2u));
      CHECK(c.bus.feedback()[4].position_deg == Approx(20.0).margin(0.5));
    }
  }
}

TEST_CASE("cycle() refuses a non-finite goal, sends none of them and still reads",
          "[bus][compact]") {
  Configured c;
  REQUIRE(c.bus.set_torque(true).ok());
  std::vector<double> goals(16, 0.0);
  goals[9] = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t sent_before = c.bus.health().bytes_sent;
  c.t += 0.01;
  const CycleResult r = c.bus.cycle(goals, c.t);
  REQUIRE(r.write);
  CHECK(r.write->status == BusStatus::Fault);
  CHECK_THAT(r.write->message, Contains("not a finite number"));
  CHECK(r.read.ok());
  CHECK(c.bus.health().bytes_sent - sent_before == 14 + 16);  // the read request alone
  CHECK(c.bus.health().connected);
}
