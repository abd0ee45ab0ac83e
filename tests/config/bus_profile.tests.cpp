// A robot profile's buses: one [bus] table or [[bus]] tables with the modules each carries, and
// every way such a layout can be wrong, located.

#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <fstream>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "snake/config/file_check.hpp"
#include "snake/config/robot_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

/// Four modules (lines 1-34), servo ids 1, 2, 1, 2: the bus section follows on line 35.
const std::string kModules = R"(schema = 1
name = "four"
description = "four modules"
even_modules = "vertical"
module_length_mm = 57.0
module_mass_kg = 0.16
joint_min_deg = -90.0
joint_max_deg = 90.0
max_joint_speed_deg_s = 240.0
max_joint_accel_deg_s2 = 3000.0
stop_policy = "hold"

[servo]
model = "xm430-w350"
temperature_limit_c = 70.0
current_limit_ma = 1500.0

[[module]]
id = 1
zero_offset_deg = 0.0
direction = 1
[[module]]
id = 2
zero_offset_deg = 0.0
direction = 1
[[module]]
id = 1
zero_offset_deg = 0.0
direction = 1
[[module]]
id = 2
zero_offset_deg = 0.0
direction = 1

)";

/// Two buses, modules 0-1 on the first and 2-3 on the second (lines 35-43).
const std::string kTwoBuses = R"([[bus]]
port = "/dev/ttyUSB0"
baud = 4000000
protocol = 2.0
modules = ["0-1"]
[[bus]]
port = "/dev/ttyUSB1"
baud = 1000000
modules = [2, 3]
)";

/// kModules with servo ids 1..4 (the same lines), for one bus of every module.
std::string unique_ids() {
  std::string text = kModules;
  text.replace(text.rfind("id = 2"), 6, "id = 4");
  text.replace(text.rfind("id = 1"), 6, "id = 3");
  return text;
}

/// The errors of unique_ids() followed by `bus`.
Errors one_bus_errors(const std::string& bus) {
  return errors_of(load_robot_text(unique_ids() + bus, "r.toml"));
}

Loaded<RobotModel> load(const std::string& buses) {
  return load_robot_text(kModules + buses, "r.toml");
}

Errors bus_errors(const std::string& buses) {
  return errors_of(load(buses));
}

std::vector<std::size_t> indices(std::initializer_list<std::size_t> list) {
  return std::vector<std::size_t>(list);
}

}  // namespace

TEST_CASE("One [bus] table is one bus carrying every module, with its port when given",
          "[config][bus]") {
  const std::string text = unique_ids();
  const Loaded<RobotModel> plain =
      load_robot_text(text + "[bus]\nprotocol = 2.0\nbaud = 2000000\n", "r.toml");
  for (const Diagnostic& d : plain.diagnostics) INFO(format_diagnostic(d));
  REQUIRE(plain.ok());
  REQUIRE(plain.value->buses.size() == 1);
  const BusSpec& bus = plain.value->buses.front();
  CHECK(bus.port.empty());  // the one given with --port
  CHECK(bus.baud == 2000000);
  CHECK(bus.protocol_version == 2.0);
  CHECK(bus.modules == indices({0, 1, 2, 3}));
  CHECK(plain.value->baud == 2000000);
  CHECK(plain.value->bus_layout().size() == 1);

  const Loaded<RobotModel> named = load_robot_text(
      text + "[bus]\nprotocol = 2.0\nbaud = 1000000\nport = \"/dev/ttyUSB3\"\n", "r.toml");
  REQUIRE(named.ok());
  REQUIRE(named.value->buses.size() == 1);
  CHECK(named.value->buses.front().port == "/dev/ttyUSB3");
}

TEST_CASE("[[bus]] tables split the modules over ports, ranges and indices alike",
          "[config][bus]") {
  const Loaded<RobotModel> r = load(kTwoBuses);
  for (const Diagnostic& d : r.diagnostics) INFO(format_diagnostic(d));
  REQUIRE(r.ok());
  const RobotModel& robot = *r.value;
  REQUIRE(robot.buses.size() == 2);
  CHECK(robot.buses[0].port == "/dev/ttyUSB0");
  CHECK(robot.buses[0].baud == 4000000);
  CHECK(robot.buses[0].protocol_version == 2.0);
  CHECK(robot.buses[0].modules == indices({0, 1}));
  CHECK(robot.buses[1].port == "/dev/ttyUSB1");
  CHECK(robot.buses[1].baud == 1000000);
  CHECK(robot.buses[1].protocol_version == 2.0);  // the default
  CHECK(robot.buses[1].modules == indices({2, 3}));
  // The robot's own baud and protocol are the first bus's.
  CHECK(robot.baud == 4000000);
  CHECK(robot.protocol_version == 2.0);
  // Two buses reuse ids 1 and 2: each bus is its own wire. Seen from the second bus, its modules
  // are the profile's modules 2 and 3.
  const RobotModel second = robot.part_for_bus(robot.buses[1]);
  REQUIRE(second.module_count() == 2);
  CHECK(second.modules[0].servo_id == 1);
  CHECK(second.modules[1].servo_id == 2);

  // A bus lists its modules in the order it addresses them, a range and an index mixed.
  const Loaded<RobotModel> mixed = load(
      "[[bus]]\nport = \"/dev/ttyUSB0\"\nbaud = 1000000\nmodules = [3, \"0-0\"]\n[[bus]]\nport = "
      "\"/dev/ttyUSB1\"\nbaud = 1000000\nmodules = [\"1-2\"]\n");
  for (const Diagnostic& d : mixed.diagnostics) INFO(format_diagnostic(d));
  REQUIRE(mixed.ok());
  CHECK(mixed.value->buses[0].modules == indices({3, 0}));
  CHECK(mixed.value->buses[1].modules == indices({1, 2}));

  // One [[bus]] may leave its port to --port.
  const Loaded<RobotModel> one = load("[[bus]]\nbaud = 1000000\nmodules = [\"0-1\", 2, 3]\n");
  REQUIRE_FALSE(one.ok());  // ids 1, 2, 1, 2 on one wire
  CHECK(messages(one.diagnostics) ==
        Errors{"r.toml:27:6: error: duplicate servo id 1 in module 2 (already used by module 0)",
               "r.toml:31:6: error: duplicate servo id 2 in module 3 (already used by module 1)"});
}

TEST_CASE("Servo ids are unique within one bus, and the error names the bus", "[config][bus]") {
  const std::string text = edit(kTwoBuses, "modules = [\"0-1\"]", "modules = [0, 1, 2]");
  CHECK(bus_errors(edit(text, "modules = [2, 3]", "modules = [3]")) ==
        Errors{"r.toml:27:6: error: duplicate servo id 1 in module 2 (already used by module 0, on "
               "the same bus [[bus]] #0)"});
}

TEST_CASE("A module on no bus or on two buses is an error naming it", "[config][bus]") {
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [2]")) ==
        Errors{"r.toml:31:6: error: module 3 (servo id 2) is on no bus: add it to the 'modules' of "
               "a [[bus]]"});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [1, 2, 3]")) ==
        Errors{"r.toml:43:12: error: module 1 is on [[bus]] #0 and on [[bus]] #1: a module is on "
               "exactly one bus"});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [\"0-1\"]", "modules = [\"0-1\", 1]")) ==
        Errors{"r.toml:39:19: error: 'modules' in [[bus]] #0 lists module 1 twice"});
}

TEST_CASE("Module indices out of range and malformed ranges are located", "[config][bus]") {
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [2, 4]")) ==
        Errors{"r.toml:43:15: error: 'modules' in [[bus]] #1 lists module 4, but the profile has "
               "4 modules (0 to 3)"});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [\"2-4\"]")) ==
        Errors{"r.toml:43:12: error: 'modules' in [[bus]] #1 lists module 4, but the profile has "
               "4 modules (0 to 3)"});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [2, -3]")) ==
        Errors{"r.toml:43:15: error: 'modules' in [[bus]] #1 lists module -3; module indices "
               "start at 0 (the head)"});
  for (const char* bad : {"2-", "-3", "2..3", "2 - 3", "two-3", "2-3-4", ""}) {
    INFO(bad);
    CHECK(bus_errors(
              edit(kTwoBuses, "modules = [2, 3]", std::string("modules = [\"") + bad + "\"]")) ==
          Errors{std::string("r.toml:43:12: error: 'modules' in [[bus]] #1: \"") + bad +
                 "\" is not a module index range such as \"0-15\" (first-last, both included)"});
  }
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [\"3-2\"]")) ==
        Errors{"r.toml:43:12: error: 'modules' in [[bus]] #1: the range \"3-2\" runs backwards "
               "(write \"2-3\")"});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [2, 3.0]")) ==
        Errors{"r.toml:43:15: error: 'modules' in [[bus]] #1 lists a floating-point number; "
               "module indices are integers (0 = head) or ranges such as \"0-15\""});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = \"2-3\"")) ==
        Errors{"r.toml:43:11: error: 'modules' in [[bus]] #1 must be an array, not a string"});
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]\n", "")) ==
        Errors{"r.toml:40:1: error: missing key 'modules' in [[bus]] #1"});
}

TEST_CASE("Each of several buses names its own port", "[config][bus]") {
  CHECK(bus_errors(edit(kTwoBuses, "port = \"/dev/ttyUSB1\"", "port = \"/dev/ttyUSB0\"")) ==
        Errors{"r.toml:41:8: error: 'port' in [[bus]] #1 is \"/dev/ttyUSB0\", the port of "
               "[[bus]] #0 already: each bus is its own serial port"});
  CHECK(bus_errors(edit(kTwoBuses, "port = \"/dev/ttyUSB1\"\n", "")) ==
        Errors{"r.toml:40:1: error: missing key 'port' in [[bus]] #1"});
  CHECK(bus_errors(edit(kTwoBuses, "port = \"/dev/ttyUSB1\"", "port = \"\"")) ==
        Errors{"r.toml:41:8: error: 'port' in [[bus]] #1 is empty: name the serial port, e.g. "
               "\"/dev/ttyUSB0\""});
  CHECK(bus_errors(edit(kTwoBuses, "port = \"/dev/ttyUSB1\"", "port = 1")) ==
        Errors{"r.toml:41:8: error: 'port' in [[bus]] #1 must be a string, not an integer"});
}

TEST_CASE("A bus's protocol is 1.0 or 2.0 and the servo model's", "[config][bus]") {
  // Before protocol 1.0 existed, any protocol but 2.0 was "outside [2, 2]". Now 1.0 is read, and
  // refused when the servos speak 2.0.
  CHECK(one_bus_errors("[bus]\nprotocol = 1.0\nbaud = 1000000\n") ==
        Errors{"r.toml:36:12: error: 'protocol' in [bus] is 1.0, but the xm430-w350 speaks "
               "protocol 2.0"});
  CHECK(one_bus_errors("[bus]\nprotocol = 1.5\nbaud = 1000000\n") ==
        Errors{"r.toml:36:12: error: 'protocol' in [bus] is 1.5; Dynamixel servos speak protocol "
               "1.0 or 2.0"});
  CHECK(one_bus_errors("[bus]\nprotocol = 3\nbaud = 1000000\n") ==
        Errors{"r.toml:36:12: error: 'protocol' in [bus] is 3; Dynamixel servos speak protocol "
               "1.0 or 2.0"});
  CHECK(one_bus_errors("[bus]\nprotocol = \"2.0\"\nbaud = 1000000\n") ==
        Errors{"r.toml:36:12: error: 'protocol' in [bus] must be a number, not a string"});
  CHECK(one_bus_errors("[bus]\nbaud = 1000000\n") ==
        Errors{"r.toml:35:1: error: missing key 'protocol' in [bus]"});
  CHECK(bus_errors(edit(kTwoBuses, "baud = 1000000\n", "baud = 1000000\nprotocol = 1\n")) ==
        Errors{"r.toml:43:12: error: 'protocol' in [[bus]] #1 is 1.0, but the xm430-w350 speaks "
               "protocol 2.0"});
}

TEST_CASE("A bus's baud rate is one Dynamixel supports", "[config][bus]") {
  CHECK(bus_errors(edit(kTwoBuses, "baud = 1000000", "baud = 1500000")) ==
        Errors{"r.toml:42:8: error: 'baud' in [[bus]] #1 is 1500000; Dynamixel X-series support "
               "9600, 57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000"});
  CHECK(bus_errors(edit(kTwoBuses, "baud = 1000000\n", "")) ==
        Errors{"r.toml:40:1: error: missing key 'baud' in [[bus]] #1"});
}

TEST_CASE("An unknown key in a bus is an error with a suggestion", "[config][bus]") {
  CHECK(bus_errors(edit(kTwoBuses, "modules = [2, 3]", "modules = [2, 3]\nmodule = [3]")) ==
        Errors{"r.toml:44:1: error: unknown key 'module' in [[bus]] #1 (did you mean "
               "'modules'?)"});
  CHECK(one_bus_errors("[bus]\nprotocol = 2.0\nbaud = 1000000\nmodules = [\"0-3\"]\n") ==
        Errors{"r.toml:38:1: error: unknown key 'modules' in [bus]"});
}

TEST_CASE("[bus] and [[bus]] cannot both appear, and bus must be one or the other",
          "[config][bus]") {
  CHECK(bus_errors("[bus]\nprotocol = 2.0\nbaud = 1000000\n" + kTwoBuses) ==
        Errors{"r.toml:38:1: error: [bus] and [[bus]] cannot both appear: write one [bus] table "
               "or [[bus]] tables"});
  CHECK(bus_errors(kTwoBuses + "[bus]\nprotocol = 2.0\nbaud = 1000000\n") ==
        Errors{"r.toml:44:1: error: [bus] and [[bus]] cannot both appear: write one [bus] table "
               "or [[bus]] tables"});
  CHECK(
      errors_of(load_robot_text(edit(unique_ids(), "[servo]", "bus = []\n\n[servo]"), "r.toml")) ==
      Errors{"r.toml:13:7: error: 'bus' in the top level must be one [bus] table or [[bus]] "
             "tables, not an empty array"});
  CHECK(errors_of(load_robot_text(edit(unique_ids(), "[servo]", "bus = 1\n\n[servo]"), "r.toml")) ==
        Errors{"r.toml:13:7: error: 'bus' in the top level must be one [bus] table or [[bus]] "
               "tables, not an integer"});
  CHECK(one_bus_errors("") == Errors{"r.toml:1:1: error: missing key 'bus' in the top level"});
}

TEST_CASE("The file check says the same of [bus] next to [[bus]]", "[config][bus]") {
  const test::TempDir dir("snake-bus-clash");
  const std::string path = dir.file("r.toml");
  std::ofstream(path) << kModules << "[bus]\nprotocol = 2.0\nbaud = 1000000\n" << kTwoBuses;
  const FileCheck check = check_file(path);
  CHECK(messages(check.diagnostics) ==
        Errors{path + ":38:1: error: [bus] and [[bus]] cannot both appear: write one [bus] table "
                      "or [[bus]] tables"});
}
