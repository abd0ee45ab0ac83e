// The dry run of a robot over several buses: a SimBus per bus behind a MultiBus, and one body
// on the ground over all of them, so a split snake moves as the whole snake does.

#include "snake/sim/split_sim_bus.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "snake/sim/sim_bus.hpp"

using namespace snake;

namespace {

RobotModel snake16(bool split) {
  RobotModel r;
  r.name = "snake16";
  for (int n = 0; n < 16; ++n) r.modules.push_back(ModuleSpec{n + 1, 0.0, 1});
  if (split) {
    BusSpec head;
    BusSpec tail;
    for (std::size_t m = 0; m < 16; ++m) (m < 7 ? head : tail).modules.push_back(m);
    r.buses = {head, tail};
  }
  return r;
}

/// Sidewinding-like goals at time t (the gait model is not needed: a wave is a wave).
std::vector<double> wave(double t) {
  std::vector<double> goals(16, 0.0);
  for (std::size_t m = 0; m < 16; ++m) {
    const double s = 0.8 * static_cast<double>(m) - 2.0 * M_PI * 0.5 * t;
    goals[m] = (m % 2 == 0 ? 15.0 * std::sin(s) : 30.0 * std::sin(s + M_PI / 4));
  }
  return goals;
}

/// Arms `bus` and plays the wave for `seconds` at 100 Hz through cycle(); the displacement.
std::pair<double, double> play(ServoBus& bus, double seconds) {
  REQUIRE_FALSE(bus.open().blocks_arming());
  REQUIRE(bus.configure().ok());
  double t = 0.0;
  bus.read_feedback(t);
  REQUIRE(bus.set_torque(true).ok());
  REQUIRE(bus.world() != nullptr);
  const double x0 = bus.world()->x_m;
  const double y0 = bus.world()->y_m;
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    t += 0.01;
    const CycleResult r = bus.cycle(wave(t), t);
    REQUIRE(r.read.ok());
  }
  return {bus.world()->x_m - x0, bus.world()->y_m - y0};
}

}  // namespace

TEST_CASE("A robot split over two buses rehearses as one body: it goes where the whole one goes",
          "[sim][split]") {
  const RobotModel whole_robot = snake16(false);
  const RobotModel split_robot = snake16(true);
  SimBusOptions options;
  options.initial_spread_deg = 0.0;
  SimBus whole(whole_robot, options);
  SplitSimBus split(split_robot, options);
  REQUIRE(split.part_count() == 2);
  CHECK(split.world()->body.size() == 17);
  const auto [wx, wy] = play(whole, 8.0);
  const auto [sx, sy] = play(split, 8.0);
  const double whole_d = std::hypot(wx, wy);
  const double split_d = std::hypot(sx, sy);
  INFO("whole " << wx << ", " << wy << "  split " << sx << ", " << sy);
  REQUIRE(whole_d > 0.1);
  // The same goals reach the same servos on either layout: the same way, about as far.
  CHECK(split_d == Approx(whole_d).epsilon(0.1));
  CHECK((wx * sx + wy * sy) / (whole_d * split_d) > 0.95);
}

TEST_CASE("A split dry run says it is split and runs each bus's servos on its own bus",
          "[sim][split]") {
  const RobotModel robot = snake16(true);
  SplitSimBus bus(robot);
  const ScanReport scan = bus.open();
  CHECK(scan.servos_found == 16);
  CHECK(bus.describe() == "DRY RUN: 16 simulated servos on 2 buses");
  CHECK(bus.part(0).chain().servos().size() == 7);
  CHECK(bus.part(1).chain().servos().size() == 9);
  CHECK(bus.simulated());
  // Unplugging one bus's adapter is that bus's fault: the robot is not connected.
  bus.part(1).set_plugged_in(false);
  bus.read_feedback(0.01);
  CHECK_FALSE(bus.health().connected);
}
