// --check of keymaps against the run they would drive: the gaits their bindings name, the
// parameter paths and values they set, the servo ids they act on, each at its binding's args.

#include "snake/config/file_check.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;

const GaitLibrary& shipped_gaits() {
  static const Loaded<GaitLibrary> lib = load_gait_dir(kRoot + "/gaits");
  REQUIRE(lib.ok());
  return *lib.value;
}

const RobotModel& shipped_robot() {
  static const Loaded<RobotModel> robot = load_robot_file(kRoot + "/robots/snake16.toml");
  REQUIRE(robot.ok());
  return *robot.value;
}

// The stop and quit every keymap needs, then one binding under test: its args on line 11.
const std::string kKeymap = R"(schema = 1
name = "test"
[[bind]]
key = "space"
action = "motion.estop"
[[bind]]
key = "q"
action = "app.quit"
[[bind]]
key = "g"
ACTION
)";

/// The diagnostics of --check on a keymap whose third binding is `binding` (TOML lines).
Errors checked(const std::string& binding, const RunTarget& target) {
  test::TempDir dir("snake-keymap-check");
  const std::string path = dir.file("k.toml");
  std::ofstream(path) << edit(kKeymap, "ACTION", binding);
  const FileCheck check = check_file(path, target);
  CHECK(check.kind == FileKind::Keymap);
  Errors out;
  // Reported relative to the file, so that the expectations need not know the folder.
  for (std::string m : messages(check.diagnostics))
    out.push_back(m.substr(dir.path.string().size() + 1));
  return out;
}

Errors checked(const std::string& binding) {
  return checked(binding, {&shipped_gaits(), &shipped_robot(), ""});
}

}  // namespace

TEST_CASE("check_file (--check) of a keymap: gait.select names a gait of the gait folder",
          "[config]") {
  CHECK(checked("action = \"gait.select\"\nargs = [\"rolling\"]").empty());
  CHECK(checked("action = \"gait.select\"\nargs = [\"roling\"]") ==
        Errors{"k.toml:12:8: error: no gait named 'roling' in the gait folder (did you mean "
               "'rolling'?)"});
  // Without a gait library, only the keymap's own rules.
  CHECK(checked("action = \"gait.select\"\nargs = [\"roling\"]", {}).empty());
}

TEST_CASE(
    "check_file (--check) of a keymap: gait.set and gait.increase name a parameter some gait "
    "has, with a value in its range",
    "[config]") {
  // A key acts on whatever gait is selected when it is pressed: a parameter of any gait will do.
  CHECK(checked("action = \"gait.set\"\nargs = [\"corner_bend.angle_deg\", 10]").empty());
  CHECK(checked("action = \"gait.increase\"\nargs = [\"lateral.amplitud_deg\"]") ==
        Errors{"k.toml:12:8: error: no gait has a parameter 'lateral.amplitud_deg' (did you mean "
               "'lateral.amplitude_deg'?)"});
  CHECK(checked("action = \"gait.set\"\nargs = [\"lateral.amplitude_deg\", 500]") ==
        Errors{"k.toml:12:8: error: 'gait.set lateral.amplitude_deg' value 500 is outside [0, 90], "
               "the widest range a gait gives it"});
}

TEST_CASE("check_file (--check) of a keymap: servo ids are the robot's", "[config]") {
  CHECK(checked("action = \"servo.reboot\"\nargs = [3]").empty());
  CHECK(checked("action = \"servo.reboot\"\nargs = [30]") ==
        Errors{"k.toml:12:8: error: 'servo.reboot 30': robot 'snake16' has no servo with id 30 "
               "(its ids: 1-16)"});
}

TEST_CASE(
    "check_file (--check) of the shipped keymaps against the shipped gaits and robot is clean",
    "[config]") {
  for (const char* name : {"default", "vim"}) {
    const FileCheck check =
        check_file(kRoot + "/keymaps/" + name + ".toml", {&shipped_gaits(), &shipped_robot(), ""});
    CHECK(check.kind == FileKind::Keymap);
    CHECK(messages(check.diagnostics) == Errors{});
  }
}
