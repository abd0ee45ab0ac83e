// A robot over several buses behind one ServoBus (MultiBus): simulated servos on each bus, the
// parts one after another and on their own workers (the deadline: multi_bus_deadline.tests.cpp).

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bus_wire.hpp"
#include "snake/bus/multi_bus.hpp"
#include "snake/bus/protocol.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

/// Eight modules over two buses: 0-3 on bus A, 4-7 on bus B, both with ids 1..4.
RobotModel two_bus_robot() {
  RobotModel r = bus_test::robot(8);
  for (std::size_t m = 0; m < 8; ++m) r.modules[m].servo_id = static_cast<int>(m % 4 + 1);
  BusSpec a;
  a.port = "A";
  a.modules = {0, 1, 2, 3};
  BusSpec b;
  b.port = "B";
  b.modules = {4, 5, 6, 7};
  r.buses = {a, b};
  return r;
}

MultiBusOptions options(bool parallel) {
  MultiBusOptions o;
  o.parallel = parallel;
  o.deadline_s = 10.0;  // never reached by a simulated cycle: these runs are deterministic
  return o;
}

/// The robot on two SimBus parts (each on its part of the robot, its own virtual clock).
struct TwoBuses {
  explicit TwoBuses(bool parallel, std::vector<std::uint8_t> missing_on_b = {})
      : robot(two_bus_robot()),
        bus(
            robot,
            [this, missing_on_b](const RobotModel& part, std::size_t b) {
              SimBusOptions o;
              o.locomotion = false;
              o.seed = 1 + b;
              sim::ChainConfig chain = SimBus::chain_config(part, o);
              if (b == 1) {
                std::erase_if(chain.servos, [&](const sim::SimulatedServoConfig& s) {
                  return std::find(missing_on_b.begin(), missing_on_b.end(), s.id) !=
                         missing_on_b.end();
                });
              }
              auto s = std::make_unique<SimBus>(part, std::move(chain));
              sims.push_back(s.get());
              return s;
            },
            options(parallel)) {}

  RobotModel robot;
  std::vector<SimBus*> sims;
  MultiBus bus;
  double t = 0.0;

  /// Module `m`'s simulated servo (on its own bus: the same ids are on both).
  sim::SimulatedServo& servo(std::size_t m) {
    sim::SimulatedServo* s = sims[m / 4]->chain().servo(static_cast<std::uint8_t>(m % 4 + 1));
    REQUIRE(s != nullptr);
    return *s;
  }
  BusResult read() { return bus.read_feedback(t += 0.01); }
  void open_and_read() {
    const ScanReport scan = bus.open();
    INFO(bus_test::findings(scan));
    REQUIRE_FALSE(scan.blocks_arming());
    REQUIRE(bus.configure().ok());
    REQUIRE(read().ok());
  }
  int servos_with_torque() {
    int n = 0;
    for (std::size_t m = 0; m < 8; ++m) n += servo(m).torque_enabled() ? 1 : 0;
    return n;
  }
};

}  // namespace

TEST_CASE("A robot on two buses opens as one: every servo found, findings named by bus",
          "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  INFO("parallel " << parallel);
  TwoBuses rig(parallel);
  const ScanReport scan = rig.bus.open();
  INFO(bus_test::findings(scan));
  CHECK(scan.servos_expected == 8);
  CHECK(scan.servos_found == 8);
  CHECK(scan.all_found());
  CHECK_FALSE(scan.blocks_arming());
  REQUIRE(scan.servos.size() == 8);
  for (const ScanReport::ServoAtStart& s : scan.servos) CHECK(s.torque == 0);
  bool from_a = false, from_b = false;
  for (const ScanReport::Finding& f : scan.findings) {
    from_a = from_a || f.message.rfind("bus 1 (DRY RUN: 4 simulated servos): ", 0) == 0;
    from_b = from_b || f.message.rfind("bus 2 (DRY RUN: 4 simulated servos): ", 0) == 0;
  }
  CHECK(from_a);
  CHECK(from_b);
  CHECK(rig.bus.health().connected);
  CHECK(rig.bus.describe() == "DRY RUN: 4 simulated servos + DRY RUN: 4 simulated servos");
  CHECK(rig.bus.simulated());
  CHECK(rig.bus.world() == nullptr);
  CHECK(rig.bus.last_scan().servos_found == 8);
}

TEST_CASE("A servo found holding is reported at the robot's module number", "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  TwoBuses rig(parallel);
  // Module 5 (bus B, id 2) holds a pose from an earlier run; module 1 (bus A, id 2) is limp.
  const std::uint8_t on = 1;
  REQUIRE(rig.servo(5).write(dxl2::xseries::kTorqueEnable.address, {&on, 1}) == 0);
  const ScanReport scan = rig.bus.open();
  REQUIRE(scan.servos.size() == 8);
  CHECK(scan.holding(5));
  CHECK(scan.servos[5].goal_deg.has_value());
  CHECK_FALSE(scan.holding(1));
  CHECK(scan.servos[1].torque == 0);
  CHECK(rig.bus.feedback()[5].torque_enabled);
  CHECK_FALSE(rig.bus.feedback()[1].torque_enabled);
}

TEST_CASE("A missing servo's finding names its bus and the robot's module number", "[bus][multi]") {
  TwoBuses rig(false, {3});  // bus B has no id 3: the robot's module 6
  const ScanReport scan = rig.bus.open();
  CHECK(scan.servos_found == 7);
  CHECK(scan.blocks_arming());
  CHECK_THAT(bus_test::findings(scan),
             Contains("bus 2 (DRY RUN: 4 simulated servos): servo id 3 (module 6) did not answer"));
  REQUIRE(scan.servos.size() == 8);
  CHECK(scan.servos[6].torque == -1);
  CHECK(scan.servos[2].torque == 0);
}

TEST_CASE("Goals and feedback reach each module's own servo on its own bus", "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  INFO("parallel " << parallel);
  TwoBuses rig(parallel);
  rig.open_and_read();
  REQUIRE(rig.bus.set_torque(true).ok());
  CHECK(rig.servos_with_torque() == 8);
  for (std::size_t m = 0; m < 8; ++m) CHECK(rig.bus.feedback()[m].torque_enabled);

  std::vector<double> goals(8);
  for (std::size_t m = 0; m < 8; ++m) goals[m] = 10.0 + 4.0 * static_cast<double>(m);
  for (int i = 0; i < 150; ++i) {
    const CycleResult r = rig.bus.cycle(goals, rig.t += 0.01);
    REQUIRE(r.write);
    REQUIRE(r.write->ok());
    REQUIRE(r.read.ok());
  }
  for (std::size_t m = 0; m < 8; ++m) {
    INFO("module " << m);
    CHECK(rig.servo(m).goal_position_ticks() ==
          static_cast<std::int32_t>(xunits::goal_ticks(rig.robot.joint_to_servo_deg(m, goals[m]))));
    const ServoFeedback& f = rig.bus.feedback()[m];
    CHECK_FALSE(f.stale);
    CHECK(f.last_ok_s == rig.t);
    CHECK_THAT(f.position_deg, Catch::Matchers::WithinAbs(goals[m], 1.0));
  }
  // write_goals() alone splits the same way.
  goals[7] = -20.0;
  REQUIRE(rig.bus.write_goals(goals).ok());
  CHECK(rig.servo(7).goal_position_ticks() ==
        static_cast<std::int32_t>(xunits::goal_ticks(rig.robot.joint_to_servo_deg(7, -20.0))));
  CHECK(rig.servo(3).goal_position_ticks() ==
        static_cast<std::int32_t>(xunits::goal_ticks(rig.robot.joint_to_servo_deg(3, goals[3]))));
}

TEST_CASE("Goals that are not one finite number per module reach no bus", "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  TwoBuses rig(parallel);
  rig.open_and_read();
  REQUIRE(rig.bus.set_torque(true).ok());
  const std::int32_t before0 = rig.servo(0).goal_position_ticks();
  const std::int32_t before6 = rig.servo(6).goal_position_ticks();
  std::vector<double> goals(8, 30.0);
  goals[6] = std::nan("");
  const BusResult r = rig.bus.write_goals(goals);
  CHECK(r.status == BusStatus::Fault);
  CHECK_THAT(r.message, Contains("module 6"));
  const CycleResult c = rig.bus.cycle(std::vector<double>(7, 30.0), rig.t += 0.01);
  REQUIRE(c.write);
  CHECK(c.write->status == BusStatus::Fault);
  CHECK(c.read.ok());  // the read still happens
  CHECK(rig.servo(0).goal_position_ticks() == before0);
  CHECK(rig.servo(6).goal_position_ticks() == before6);
}

TEST_CASE("One bus unplugged: the robot is faulted, the other bus keeps being read fresh",
          "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  INFO("parallel " << parallel);
  TwoBuses rig(parallel);
  rig.open_and_read();
  REQUIRE(rig.bus.set_torque(true).ok());
  const std::int32_t goal0 = rig.servo(0).goal_position_ticks();

  rig.sims[1]->set_plugged_in(false);
  CHECK(rig.read().status == BusStatus::Fault);
  CHECK_FALSE(rig.bus.health().connected);
  for (int i = 0; i < 30; ++i) {
    // As the control loop does: read, and try to reconnect while not connected.
    const BusResult r = rig.read();
    CHECK(r.status == BusStatus::Fault);
    CHECK_FALSE(rig.bus.try_reconnect(rig.t));
    CHECK_FALSE(rig.bus.health().connected);
    for (std::size_t m = 0; m < 4; ++m) {
      CHECK_FALSE(rig.bus.feedback()[m].stale);
      CHECK(rig.bus.feedback()[m].last_ok_s == rig.t);
    }
    for (std::size_t m = 4; m < 8; ++m) CHECK(rig.bus.feedback()[m].stale);
  }
  // A fault on one bus stops the whole robot: no goals go to the bus that is still there.
  const BusResult w = rig.bus.write_goals(std::vector<double>(8, 25.0));
  CHECK(w.status == BusStatus::Fault);
  CHECK_THAT(w.message, StartsWith("bus 2 ("));
  CHECK(rig.servo(0).goal_position_ticks() == goal0);
  CHECK_FALSE(rig.bus.set_torque(true).ok());

  rig.sims[1]->set_plugged_in(true);
  bool back = false;
  for (int i = 0; i < 1000 && !back; ++i) {
    rig.read();
    back = rig.bus.try_reconnect(rig.t);
  }
  REQUIRE(back);
  CHECK(rig.bus.health().connected);
  CHECK(rig.bus.health().reconnects >= 1);
  CHECK(rig.bus.last_scan().servos_found == 8);
  // Reconnected means limp everywhere, as one reconnected bus is: the bus that stayed up too.
  CHECK(rig.servos_with_torque() == 0);
  for (std::size_t m = 0; m < 8; ++m) CHECK_FALSE(rig.bus.feedback()[m].torque_enabled);
  REQUIRE(rig.bus.last_scan().servos.size() == 8);
  for (const ScanReport::ServoAtStart& s : rig.bus.last_scan().servos) CHECK(s.torque == 0);
  REQUIRE(rig.read().ok());
  for (std::size_t m = 0; m < 8; ++m) CHECK(rig.bus.feedback()[m].last_ok_s == rig.t);
  CHECK(rig.bus.set_torque(true).ok());
  CHECK(rig.servos_with_torque() == 8);
}

TEST_CASE("Arming is all-or-nothing: one bus refusing leaves no servo with torque",
          "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  const std::size_t refusing = GENERATE(0u, 1u);
  INFO("parallel " << parallel << ", refusing bus " << refusing + 1);
  TwoBuses rig(parallel);
  rig.open_and_read();
  rig.sims[refusing]->chain().faults().silent_ids = {2};
  rig.read();
  const BusResult r = rig.bus.set_torque(true);
  CHECK_FALSE(r.ok());
  CHECK_THAT(r.message, StartsWith("bus " + std::to_string(refusing + 1) + " ("));
  CHECK(rig.servos_with_torque() == 0);
  for (std::size_t m = 0; m < 8; ++m) CHECK_FALSE(rig.bus.feedback()[m].torque_enabled);
}

TEST_CASE("A failed arming keeps the servos that held before holding", "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  TwoBuses rig(parallel);
  rig.open_and_read();
  REQUIRE(rig.bus.set_servo_torque(1, true).ok());  // module 1 (bus A, id 2) holds
  REQUIRE(rig.servo(1).torque_enabled());
  rig.sims[1]->chain().faults().silent_ids = {3};
  rig.read();
  CHECK_FALSE(rig.bus.set_torque(true).ok());
  CHECK(rig.servo(1).torque_enabled());
  CHECK(rig.bus.feedback()[1].torque_enabled);
  CHECK(rig.servos_with_torque() == 1);
}

TEST_CASE("Single-servo calls reach the module's servo on its own bus", "[bus][multi]") {
  const bool parallel = GENERATE(false, true);
  INFO("parallel " << parallel);
  TwoBuses rig(parallel);
  rig.open_and_read();

  SECTION("ping") {
    rig.sims[1]->chain().faults().silent_ids = {2};  // module 5; module 1 is id 2 on bus A
    PingReply reply;
    CHECK(rig.bus.ping(1, reply).ok());
    const BusResult r = rig.bus.ping(5, reply);
    CHECK_FALSE(r.ok());
    CHECK_THAT(r.message, StartsWith("bus 2 ("));
    CHECK(rig.bus.ping(4, reply).ok());
    CHECK(rig.bus.ping(8, reply).status == BusStatus::Fault);
  }
  SECTION("led") {
    REQUIRE(rig.bus.set_led(6, true).ok());
    CHECK(rig.servo(6).control_table()[dxl2::xseries::kLed.address] == 1);
    CHECK(rig.servo(2).control_table()[dxl2::xseries::kLed.address] == 0);
    CHECK(rig.bus.feedback()[6].led_on);
    CHECK_FALSE(rig.bus.feedback()[2].led_on);
  }
  SECTION("torque of one servo") {
    REQUIRE(rig.bus.set_servo_torque(7, true).ok());
    CHECK(rig.servo(7).torque_enabled());
    CHECK_FALSE(rig.servo(3).torque_enabled());
    CHECK(rig.servos_with_torque() == 1);
  }
  SECTION("reboot in steps") {
    const auto overheating = static_cast<std::uint8_t>(dxl2::HardwareError::Overheating);
    rig.servo(1).inject_hardware_error(overheating);
    rig.servo(5).inject_hardware_error(overheating);
    std::string why;
    REQUIRE(rig.bus.start_reboot(5, rig.t, why));
    CHECK(rig.bus.rebooting() == std::optional<std::size_t>(5));
    CHECK_FALSE(rig.bus.start_reboot(1, rig.t, why));
    std::optional<BusResult> r;
    for (int i = 0; i < 1000 && !r; ++i) {
      rig.read();
      r = rig.bus.step_reboot(rig.t);
    }
    REQUIRE(r);
    INFO(r->message);
    CHECK(r->ok());
    CHECK_FALSE(rig.bus.rebooting());
    CHECK(rig.servo(5).hardware_error_status() == 0);
    CHECK(rig.servo(1).hardware_error_status() == overheating);
  }
  SECTION("blocking reboot") {
    rig.servo(4).inject_hardware_error(static_cast<std::uint8_t>(dxl2::HardwareError::Overload));
    rig.servo(0).inject_hardware_error(static_cast<std::uint8_t>(dxl2::HardwareError::Overload));
    CHECK(rig.bus.reboot(4).ok());
    CHECK(rig.servo(4).hardware_error_status() == 0);
    CHECK(rig.servo(0).hardware_error_status() != 0);
  }
  SECTION("inspect") {
    std::string why;
    REQUIRE(rig.bus.start_inspect(6, rig.t, why));
    ServoDetails details;
    std::optional<BusResult> r;
    for (int i = 0; i < 50 && !r; ++i) r = rig.bus.step_inspect(rig.t += 0.01, details);
    REQUIRE(r);
    CHECK(r->ok());
    CHECK(details.ok);
    CHECK(details.module == 6);
  }
}

TEST_CASE("A bus layout that does not carry every module once is refused", "[bus][multi]") {
  RobotModel r = two_bus_robot();
  const auto build = [](const RobotModel& robot) {
    MultiBus bus(
        robot,
        [](const RobotModel& part, std::size_t) {
          SimBusOptions o;
          o.locomotion = false;
          return std::make_unique<SimBus>(part, o);
        },
        options(false));
  };
  CHECK_NOTHROW(build(r));
  RobotModel missing = r;
  missing.buses[1].modules = {4, 5, 6};
  CHECK_THROWS_AS(build(missing), std::invalid_argument);
  RobotModel twice = r;
  twice.buses[1].modules = {3, 4, 5, 6, 7};
  CHECK_THROWS_AS(build(twice), std::invalid_argument);
  std::vector<std::unique_ptr<ServoBus>> one;
  const RobotModel part = r.part_for_bus(r.buses[0]);
  one.push_back(std::make_unique<SimBus>(part));
  CHECK_THROWS_AS(MultiBus(r, std::move(one), options(false)), std::invalid_argument);
}

TEST_CASE("The robot's health adds up every bus's bytes and layout changes", "[bus][multi]") {
  for (const bool parallel : {false, true}) {
    DYNAMIC_SECTION("parallel: " << parallel) {
      TwoBuses two(parallel);
      two.open_and_read();
      for (int i = 0; i < 5; ++i) two.read();
      const BusHealth whole = two.bus.health();
      const BusHealth a = two.sims[0]->health();
      const BusHealth b = two.sims[1]->health();
      CHECK(a.bytes_sent > 0);
      CHECK(whole.bytes_sent == a.bytes_sent + b.bytes_sent);
      CHECK(whole.bytes_received == a.bytes_received + b.bytes_received);
      CHECK(whole.layout_changes == a.layout_changes + b.layout_changes);
      CHECK(whole.layout_changes >= 2);  // compact feedback came on at configure, on each bus
    }
  }
}
