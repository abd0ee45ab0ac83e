// The dry run's body on the ground inside SimBus: the locomotion model steps on the servos'
// measured angles, and its joint loads become the servos' currents and heat.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "snake/sim/sim_bus.hpp"

using namespace snake;

namespace {

/// The seed paper's robot: 16 modules, even ones vertical, as robots/snake16.toml.
RobotModel snake16() {
  RobotModel r;
  r.name = "snake16";
  for (int n = 0; n < 16; ++n) r.modules.push_back(ModuleSpec{n + 1, 0.0, n % 3 == 0 ? -1 : 1});
  return r;
}

/// Holds `angles` (joint degrees: the bus turns them into servo angles) for `seconds` of virtual
/// time from `t`, at 100 Hz; returns the time reached.
double hold(SimBus& bus, const std::vector<double>& angles, double seconds, double t = 0.0) {
  const int ticks = static_cast<int>(std::lround(seconds * 100.0));
  for (int i = 0; i < ticks; ++i) {
    t += 0.01;
    bus.read_feedback(t);
    bus.write_goals(angles);
  }
  return t;
}

SimBus& opened(SimBus& bus) {
  REQUIRE_FALSE(bus.open().blocks_arming());
  REQUIRE(bus.configure().ok());
  REQUIRE(bus.set_torque(true).ok());
  return bus;
}

/// Joint 2 (vertical) bent up: the three head modules stand off the ground, held by joint 2;
/// everything behind rests flat on a line. Balanced, not robustly (round modules on a line of
/// contacts tip at the slightest sideways lean, as a real snake's would): the servos start
/// exactly straight (initial_spread_deg 0) so nothing leans.
std::vector<double> head_raised() {
  std::vector<double> a(16, 0.0);
  a[2] = 40.0;
  return a;
}

SimBusOptions straight_start() {
  SimBusOptions options;
  options.initial_spread_deg = 0.0;
  return options;
}

}  // namespace

TEST_CASE("The dry run has a body on the ground: world() is valid and level, at the start",
          "[sim]") {
  const RobotModel robot = snake16();
  // Straight from power on: holding straight changes no shape, so nothing may move.
  SimBus bus(robot, straight_start());
  opened(bus);
  hold(bus, std::vector<double>(16, 0.0), 1.0);
  const WorldSample* world = bus.world();
  REQUIRE(world != nullptr);
  CHECK(world->valid);
  REQUIRE(world->body.size() == 17);
  REQUIRE(world->contact.size() == 16);
  // Straight and flat: every module rests, nothing moved.
  for (std::size_t n = 0; n < 16; ++n) CHECK(world->contact[n] == 1);
  CHECK(std::hypot(world->x_m, world->y_m) < 1e-3);

  SimBusOptions off;
  off.locomotion = false;
  SimBus bare(robot, off);
  CHECK(bare.world() == nullptr);
}

TEST_CASE("A module that lifts the body draws more current than one that rests", "[sim]") {
  const RobotModel robot = snake16();
  SimBus bus(robot, straight_start());
  opened(bus);
  hold(bus, head_raised(), 3.0);
  const WorldSample& world = *bus.world();
  INFO("joint 2 torque " << world.joint_torque_nm[2] << " N m, joint 10 "
                         << world.joint_torque_nm[10]);
  CHECK(world.contact[0] == 0);  // the head is up
  CHECK(world.contact[12] == 1);
  const double lifting = std::abs(bus.feedback()[2].current_ma);
  const double resting = std::abs(bus.feedback()[10].current_ma);
  CHECK(lifting > 50.0);
  CHECK(lifting > 4.0 * (resting + 5.0));
  // The servo's own model: the body's load is what it holds, through the torque constant.
  const sim::SimulatedServo& servo = bus.chain().servos()[2];
  const ServoMotor& motor = servo.model().motor;
  CHECK(std::abs(std::abs(servo.body_load_ma()) - std::abs(world.joint_torque_nm[2]) *
                                                      motor.stall_current_ma /
                                                      motor.stall_torque_nm) < 1e-6);
}

TEST_CASE("A lifting module warms up over minutes, --sim-heat-scale makes it faster", "[sim]") {
  const RobotModel robot = snake16();
  auto warming = [&](double heat_scale) {
    SimBusOptions options = straight_start();
    options.heat_scale = heat_scale;
    SimBus bus(robot, options);
    opened(bus);
    hold(bus, head_raised(), 120.0);
    const sim::SimulatedServo& lifting = bus.chain().servos()[2];
    const sim::SimulatedServo& resting = bus.chain().servos()[10];
    return std::pair{lifting.temperature_c() - options.ambient_c,
                     resting.temperature_c() - options.ambient_c};
  };
  const auto [lift1, rest1] = warming(1.0);
  const auto [lift50, rest50] = warming(50.0);
  INFO("rise over 2 min: lifting " << lift1 << " C (x50: " << lift50 << "), resting " << rest1
                                   << " C (x50: " << rest50 << ")");
  CHECK(lift1 > 0.0);
  CHECK(lift1 > 3.0 * std::max(rest1, 1e-6));
  CHECK(lift50 > 20.0 * lift1);
  CHECK(lift50 > 2.0);
}

TEST_CASE("The ambient temperature is where the servos start and what they cool towards", "[sim]") {
  const RobotModel robot = snake16();
  SimBusOptions options;
  options.ambient_c = 45.0;
  SimBus bus(robot, options);
  for (const sim::SimulatedServo& s : bus.chain().servos()) CHECK(s.temperature_c() == 45.0);
  SimBusOptions bad;
  bad.heat_scale = std::nan("");
  CHECK_THROWS_AS(SimBus(robot, bad), std::invalid_argument);
}

TEST_CASE("Arming holds the power-on pose without bridging loads: the body lies flat", "[sim]") {
  // Before, every joint powered on up to 5 deg off straight: the rigid, crooked body rested on a
  // few points and holding it took up to 1.35 A (a current warning and derating at every start).
  const RobotModel robot = snake16();
  SimBus bus(robot);
  REQUIRE_FALSE(bus.open().blocks_arming());
  REQUIRE(bus.configure().ok());
  std::vector<double> pose(16, 0.0);
  double t = 0.0;
  bus.read_feedback(t += 0.01);
  for (std::size_t n = 0; n < 16; ++n) pose[n] = bus.feedback()[n].position_deg;
  double lateral_spread = 0.0;
  for (std::size_t n = 0; n < 16; ++n) {
    if (robot.axis_of(n, Orientation::Upright) == Axis::Vertical) {
      CHECK(std::abs(pose[n]) < 0.1);  // one tick
    } else {
      lateral_spread = std::max(lateral_spread, std::abs(pose[n]));
    }
  }
  CHECK(lateral_spread > 1.0);  // still visibly not the zero pose
  REQUIRE(bus.set_torque(true).ok());
  hold(bus, pose, 1.0, t);
  for (std::size_t n = 0; n < 16; ++n) {
    INFO("module " << n);
    CHECK(std::abs(bus.feedback()[n].current_ma) < 50.0);
  }
}
