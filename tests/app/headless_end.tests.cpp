// The end of a headless run, on simulated servos: the bus calls that leave the robot holding its
// last pose (torque on, Bus Watchdog off) or limp (--end disarm).

#include <catch2/catch.hpp>

#include <stdlib.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "../temp_dir.hpp"
#include "headless_run.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/model/servo_model.hpp"
#include "snake/sim/sim_bus.hpp"

using namespace snake;

namespace {

struct Shipped {
  RobotModel robot;
  std::vector<GaitSpec> gaits;
};

/// The state folder of these runs (a flight record, should one fault): a temporary one, so the
/// tests never write into the home folder and run where HOME is unset.
void use_temporary_state_folder() {
  static const test::TempDir state("snake-app-state");
  ::setenv("XDG_STATE_HOME", state.path.c_str(), 1);
}

Shipped shipped() {
  use_temporary_state_folder();
  const std::string root = SNAKE_SOURCE_DIR;
  Loaded<RobotModel> robot = load_robot_file(root + "/robots/snake16.toml");
  Loaded<GaitLibrary> gaits = load_gait_dir(root + "/gaits");
  REQUIRE(robot.ok());
  REQUIRE(gaits.ok());
  return {*robot.value, gaits.value->gaits};
}

/// One second of sidewinding, as `snake-console --headless --fast --duration 1` runs it.
app::HeadlessRunConfig one_second() {
  app::HeadlessRunConfig config;
  config.duration_s = 1.0;
  config.fast = true;
  config.gait = "sidewinding";
  return config;
}

std::uint8_t bus_watchdog_units(const sim::SimulatedServo& servo) {
  std::vector<std::uint8_t> out;
  servo.read(kXSeriesControlTable.bus_watchdog.address, 1, out);
  REQUIRE(out.size() == 1);
  return out[0];
}

}  // namespace

TEST_CASE("A headless run ends holding by default: torque on, last pose, Bus Watchdog off",
          "[app]") {
  Shipped s = shipped();
  SimBus bus(s.robot);
  const std::atomic<bool> keep_going{true};
  REQUIRE(app::run_headless(s.robot, s.gaits, bus, one_second(), keep_going) == 0);

  // Long after our last frame (the watchdog set while armed is 260 ms), every servo still holds
  // with torque on where the run left it: the watchdog was turned off before the process ended.
  std::vector<std::int32_t> goals;
  for (const sim::SimulatedServo& servo : bus.chain().servos()) {
    goals.push_back(servo.goal_position_ticks());
  }
  bus.chain().advance(bus.chain().now_s() + 2.0);
  std::size_t i = 0;
  for (const sim::SimulatedServo& servo : bus.chain().servos()) {
    INFO("servo id " << int(servo.id()));
    CHECK(servo.torque_enabled());
    CHECK(bus_watchdog_units(servo) == 0);
    CHECK(servo.hardware_error_status() == 0);
    CHECK(servo.goal_position_ticks() == goals[i++]);
  }
}

TEST_CASE("A headless run with --end disarm ends limp", "[app]") {
  Shipped s = shipped();
  SimBus bus(s.robot);
  const std::atomic<bool> keep_going{true};
  app::HeadlessRunConfig config = one_second();
  config.end = app::RunEnd::Disarm;
  REQUIRE(app::run_headless(s.robot, s.gaits, bus, config, keep_going) == 0);
  for (const sim::SimulatedServo& servo : bus.chain().servos()) {
    INFO("servo id " << int(servo.id()));
    CHECK_FALSE(servo.torque_enabled());
  }
}

TEST_CASE("A headless run ended by a signal stops per the stop policy, whatever --end says",
          "[app]") {
  Shipped s = shipped();
  s.robot.stop_policy = StopPolicy::Limp;
  SimBus bus(s.robot);
  app::HeadlessRunConfig config = one_second();
  config.duration_s = 1e5;  // virtual seconds: only the signal ends it
  std::atomic<bool> keep_going{true};
  int status = -1;
  std::thread run([&] { status = app::run_headless(s.robot, s.gaits, bus, config, keep_going); });
  // The signal comes whenever it comes: early or late, the run stops per the stop policy.
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  keep_going.store(false);
  run.join();
  CHECK(status == 0);
  for (const sim::SimulatedServo& servo : bus.chain().servos()) {
    INFO("servo id " << int(servo.id()));
    CHECK_FALSE(servo.torque_enabled());
  }
}
