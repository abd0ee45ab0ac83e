// Protocol 1.0 through snake-servo-sim --protocol 1: a Protocol1Bus on the real serial path
// scanning, arming and reading AX-12A servos on the emulator's pseudo-terminal.
#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../temp_dir.hpp"
#include "emulator_process.hpp"
#include "snake/bus/protocol1_bus.hpp"
#include "snake/config/robot_loader.hpp"
#include "snake/serial/open_transport.hpp"

using namespace snake;
using Catch::Matchers::Contains;
using Clock = std::chrono::steady_clock;

namespace {

RobotModel ax12_robot(std::size_t modules) {
  RobotModel r;
  r.name = "ax12";
  r.servo_model = "ax-12a";
  r.protocol_version = 1.0;
  r.baud = 1000000;
  for (std::size_t n = 0; n < modules; ++n) {
    r.modules.push_back(ModuleSpec{static_cast<int>(n + 1), 0.0, 1, -90.0, 90.0});
  }
  return r;
}

/// robots/snake16.toml cut to its first 4 modules: a Protocol 2.0 profile the loader takes
/// before and after it learns Protocol 1.0; the emulator is told the protocol and model on its
/// command line.
std::string write_profile(const test::TempDir& dir) {
  std::ifstream in(std::string(SNAKE_SOURCE_DIR) + "/robots/snake16.toml");
  std::stringstream text;
  text << in.rdbuf();
  std::string profile = text.str();
  std::size_t at = 0;
  for (int n = 0; n < 5 && at != std::string::npos; ++n) {
    at = profile.find("[[module]]", n == 0 ? 0 : at + 1);
  }
  REQUIRE(at != std::string::npos);
  profile.resize(at);
  const std::string path = dir.file("four.toml");
  std::ofstream(path) << profile;
  return path;
}

/// The console's side of the link: a Protocol1Bus on the real serial transport, generous reply
/// margins (a busy test machine delays replies; the benchmarks measure timing).
struct P1Console {
  explicit P1Console(const std::string& port, RobotModel r)
      : robot(std::move(r)), start(Clock::now()) {
    DynamixelBusOptions options;
    options.reply_margin_s = 0.02;
    const int baud = robot.baud;
    const auto t0 = start;
    bus = std::make_unique<Protocol1Bus>(
        robot,
        [port, baud](std::string& error) -> std::unique_ptr<Transport> {
          OpenResult<Transport> opened = open_transport(port, baud);
          if (!opened) error = opened.error.message;
          return std::move(opened.transport);
        },
        [t0] { return std::chrono::duration<double>(Clock::now() - t0).count(); }, options);
  }
  double now_s() const { return std::chrono::duration<double>(Clock::now() - start).count(); }

  RobotModel robot;
  Clock::time_point start;
  std::unique_ptr<Protocol1Bus> bus;
};

std::string findings(const ScanReport& report) {
  std::string all;
  for (const auto& f : report.findings) all += f.message + "\n";
  return all;
}

}  // namespace

TEST_CASE(
    "A Protocol1Bus scans, arms and reads 4 AX-12A servos through snake-servo-sim "
    "--protocol 1",
    "[emulator][protocol1]") {
  const test::TempDir dir("snake-p1-emulator");
  testing::EmulatorProcess sim(
      SNAKE_SERVO_SIM, {"--robot", write_profile(dir), "--protocol", "1", "--model", "ax-12a"});
  INFO(sim.error());
  REQUIRE(sim.ok());
  REQUIRE(sim.wait_for_output("\n"));
  CHECK_THAT(sim.output(), Contains("4 servos (ids 1-4, ax-12a, Protocol 1.0) at 1000000 baud"));

  P1Console console(sim.link(), ax12_robot(4));
  Protocol1Bus& bus = *console.bus;
  const ScanReport report = bus.open();
  INFO(findings(report));
  CHECK(report.servos_found == 4);
  CHECK(report.all_found());
  CHECK_FALSE(report.blocks_arming());
  CHECK_THAT(findings(report), Contains("found 4 of 4 servos on " + sim.link()));
  CHECK_THAT(bus.describe(), Contains("(Protocol 1.0)"));
  PingReply ping;
  REQUIRE(bus.ping(0, ping).ok());
  CHECK(ping.model_number == 12);

  REQUIRE(bus.configure().ok());
  REQUIRE(bus.set_torque(true).ok());
  const std::vector<double> goals(4, 15.0);
  bool there = false;
  // The servos move at 240 deg/s: 15 deg takes well under a second; 10 s is the margin.
  for (int tick = 0; tick < 1000 && !there; ++tick) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const BusResult read = bus.read_feedback(console.now_s());
    REQUIRE(read.status != BusStatus::Fault);
    REQUIRE(bus.write_goals(goals).ok());
    there = true;
    for (const ServoFeedback& f : bus.feedback()) {
      there = there && !f.stale && std::abs(f.position_deg - 15.0) < 1.0;
    }
  }
  CHECK(there);
  for (const ServoFeedback& f : bus.feedback()) {
    CHECK(f.torque_enabled);
    CHECK_FALSE(f.current_sensed);
    CHECK(f.voltage_v > 11.0);
  }
  CHECK(bus.set_torque(false).ok());
  bus.close();
}

// The profile loader's `[bus] protocol = 1.0`: tests/data/ax12_snake.toml on both sides.
TEST_CASE("The AX-12A test profile drives snake-servo-sim and a Protocol1Bus as it says",
          "[emulator][protocol1]") {
  const std::string profile = std::string(SNAKE_SOURCE_DIR) + "/tests/data/ax12_snake.toml";
  Loaded<RobotModel> loaded = load_robot_file(profile);
  std::string diagnostics;
  for (const Diagnostic& d : loaded.diagnostics) diagnostics += format_diagnostic(d) + "\n";
  INFO(diagnostics);
  REQUIRE(loaded.ok());
  CHECK(loaded.value->protocol_version == 1.0);
  CHECK(loaded.value->servo_model == "ax-12a");
  CHECK(loaded.value->module_count() == 8);
  testing::EmulatorProcess sim(SNAKE_SERVO_SIM, {"--robot", profile});
  INFO(sim.error());
  REQUIRE(sim.ok());
  REQUIRE(sim.wait_for_output("\n"));
  CHECK_THAT(sim.output(), Contains("8 servos (ids 1-8, ax-12a, Protocol 1.0)"));
  P1Console console(sim.link(), *loaded.value);
  const ScanReport report = console.bus->open();
  INFO(findings(report));
  CHECK(report.all_found());
  CHECK_FALSE(report.blocks_arming());
  CHECK(console.bus->read_feedback(console.now_s()).ok());
}
