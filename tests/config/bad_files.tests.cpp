// Every way a file can be wrong gets its own exact diagnostic, located at line:column.

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

#include "../temp_dir.hpp"
#include "diagnostic_text.hpp"
#include "sequence_text.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

/// The test gait the sequence tests use too (sequence_text.hpp).
const std::string& kGait = snake::testing::kWaveGait;

const std::string kRobot = R"(schema = 1
name = "tiny"
description = "three modules"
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

[bus]
protocol = 2.0
baud = 1000000

[[module]]
id = 1
zero_offset_deg = 0.0
direction = 1

[[module]]
id = 2
zero_offset_deg = 0.0
direction = 1

[[module]]
id = 3
zero_offset_deg = 0.0
direction = 1
)";

Errors gait_errors(const std::string& text) {
  return errors_of(load_gait_text(text, "g.toml"));
}

Errors robot_errors(const std::string& text) {
  return errors_of(load_robot_text(text, "r.toml"));
}

}  // namespace

TEST_CASE("The test files themselves are valid", "[config]") {
  CHECK(load_gait_text(kGait, "g.toml").ok());
  const Loaded<RobotModel> r = load_robot_text(kRobot, "r.toml");
  CHECK(r.ok());
  REQUIRE(r.value);
  CHECK(r.value->module_count() == 3);
}

TEST_CASE("A misspelt gait key is unknown with a suggestion and the real one missing", "[config]") {
  CHECK(gait_errors(edit(kGait, "amplitude_deg = 30.0\nspatial", "amplitud_deg = 30.0\nspatial")) ==
        Errors{"g.toml:5:1: error: missing key 'amplitude_deg' in [vertical]",
               "g.toml:7:1: error: unknown key 'amplitud_deg' in [vertical] (did you mean "
               "'amplitude_deg'?)"});
}

TEST_CASE("A gait value of the wrong type is an error at the value", "[config]") {
  CHECK(gait_errors(edit(kGait, "phase_deg = 45.0", "phase_deg = \"45\"")) ==
        Errors{"g.toml:17:13: error: 'phase_deg' in [lateral] must be a number, not a string"});
}

TEST_CASE("A gait value outside its range is an error at the value", "[config]") {
  CHECK(gait_errors(edit(kGait,
                         "amplitude_deg = 30.0\nspatial_freq_deg = 45.0\ntemporal_freq_deg_s "
                         "= 180.0\nphase_deg = 45.0",
                         "amplitude_deg = 120.0\nspatial_freq_deg = 45.0\ntemporal_freq_deg_s = "
                         "180.0\nphase_deg = 45.0")) ==
        Errors{"g.toml:14:17: error: 'lateral.amplitude_deg' is 120, outside its range [0, 90]"});
}

TEST_CASE("A gait without its lateral table is an error", "[config]") {
  const std::string text = kGait.substr(0, kGait.find("[lateral]"));
  CHECK(gait_errors(text) == Errors{"g.toml:1:1: error: missing key 'lateral' in the top level"});
}

TEST_CASE("TOML syntax errors are located", "[config]") {
  CHECK(gait_errors(edit(kGait, "phase_deg = 0.0", "phase_deg = ")) ==
        Errors{"g.toml:10:13: error: expected value, saw '\\n'"});
}

TEST_CASE("A duplicate key is an error and never a silent choice", "[config]") {
  CHECK(gait_errors(edit(kGait, "phase_deg = 0.0", "phase_deg = 0.0\nphase_deg = 1.0")) ==
        Errors{"g.toml:11:13: error: cannot redefine existing floating-point 'phase_deg'"});
}

TEST_CASE("Schema and name and tuning mistakes are all reported at once", "[config]") {
  std::string text = edit(kGait, "schema = 1", "schema = 2");
  text = edit(text, "name = \"wave\"", "name = \"Side Wave\"");
  text +=
      "\n[tuning.lateral]\namplitude_deg = { min = 10.0, max = 5.0, step = 1.0 }\n"
      "phase = { min = 0.0, max = 90.0, step = 5.0 }\n";
  CHECK(gait_errors(text) ==
        Errors{"g.toml:1:10: error: 'schema' in the top level is 2, outside [1, 1]",
               "g.toml:2:8: error: 'name' must be lower case letters, digits and '_', starting "
               "with a letter (it is used by --gait)"});
  // Tuning is checked once the structure is sound.
  text = edit(text, "schema = 2", "schema = 1");
  text = edit(text, "name = \"Side Wave\"", "name = \"wave\"");
  CHECK(gait_errors(text) ==
        Errors{"g.toml:20:17: error: [tuning] 'lateral.amplitude_deg': min must be below max",
               "g.toml:21:9: error: [tuning] names 'lateral.phase', which is not a parameter of "
               "this gait (did you mean 'lateral.phase_deg'?)"});
}

TEST_CASE("Segment mistakes are located", "[config]") {
  const std::string text =
      kGait +
      "\n[[segment]]\nname = \"rear\"\nfrom_fraction = 0.7\nto_fraction = 0.5\n"
      "[segment.lateral]\nnegate = [\"phase\"]\n";
  CHECK(gait_errors(text) ==
        Errors{"g.toml:21:17: error: 'from_fraction' must be below 'to_fraction'",
               "g.toml:24:11: error: 'negate' in [segment.lateral] of 'rear' lists wave keys such "
               "as 'phase_deg', not 'phase'"});
}

TEST_CASE("A gait directory with two gaits of one name is an error", "[config]") {
  const test::TempDir folder("snake-gaits-duplicate");
  const std::string dir = folder.path.string();
  for (const char* f : {"/a.toml", "/b.toml"}) {
    std::FILE* file = std::fopen((dir + f).c_str(), "w");
    std::fputs(kGait.c_str(), file);
    std::fclose(file);
  }
  const Loaded<GaitLibrary> lib = load_gait_dir(dir);
  CHECK_FALSE(lib.value);
  CHECK(messages(lib.diagnostics) ==
        Errors{dir + "/b.toml: error: gait name 'wave' is already used by " + dir + "/a.toml"});
}

TEST_CASE("Duplicate servo ids name both modules", "[config]") {
  CHECK(robot_errors(edit(kRobot, "id = 3", "id = 1")) ==
        Errors{"r.toml:33:6: error: duplicate servo id 1 in module 2 (already used by module 0)"});
}

TEST_CASE("Every robot profile problem is reported at once", "[config]") {
  std::string text = edit(kRobot, "stop_policy = \"hold\"", "stop_policy = \"coast\"");
  text = edit(text, "baud = 1000000", "baud = 12345");
  text = edit(text, "direction = 1", "direction = 0");
  text = edit(text, "module_mass_kg = 0.16", "module_mass_kg = 0.16\nmodule_mas_kg = 0.2");
  text = edit(text, "temperature_limit_c = 70.0", "temperature_limit_c = 85.0");
  text = edit(text, "model = \"xm430-w350\"", "model = \"xm430\"");
  CHECK(robot_errors(text) ==
        Errors{
            "r.toml:7:1: error: unknown key 'module_mas_kg' in the top level (did you mean "
            "'module_mass_kg'?)",
            "r.toml:12:15: error: 'stop_policy' in the top level is 'coast'; expected one of "
            "'hold', 'limp'",
            "r.toml:15:9: error: 'model' in [servo] is 'xm430'; expected one of 'xm430-w350', "
            "'xm430-w210', 'xm540-w270', 'xl430-w250', 'ax-12a', 'ax-18a', 'mx-28', 'mx-64', "
            "'mx-106'",
            "r.toml:21:8: error: 'baud' in [bus] is 12345; Dynamixel X-series support 9600, "
            "57600, 115200, 1000000, 2000000, 3000000, 4000000, 4500000",
            "r.toml:26:13: error: 'direction' in [[module]] #0 must be 1 or -1",
        });
}

TEST_CASE("The console's temperature limit must be below the firmware's", "[config]") {
  CHECK(robot_errors(edit(kRobot, "temperature_limit_c = 70.0", "temperature_limit_c = 85.0")) ==
        Errors{"r.toml:15:23: error: 'temperature_limit_c' in [servo] is 85 C, above the "
               "xm430-w350 firmware limit of 80 C"});
}

TEST_CASE("A robot needs modules and a module needs an id", "[config]") {
  const std::string no_modules = kRobot.substr(0, kRobot.find("[[module]]"));
  CHECK(robot_errors(no_modules) ==
        Errors{"r.toml:1:1: error: missing key 'module' in the top level"});
  CHECK(robot_errors(edit(kRobot, "id = 2\n", "")) ==
        Errors{"r.toml:27:1: error: missing key 'id' in [[module]] #1"});
}

TEST_CASE("A wrong type in a robot profile says what was expected", "[config]") {
  CHECK(robot_errors(edit(kRobot, "baud = 1000000", "baud = \"fast\"")) ==
        Errors{"r.toml:20:8: error: 'baud' in [bus] must be an integer, not a string"});
}

namespace {

/// kRobot with a [ground] table of `lines` (on lines 19 and on) before [bus].
std::string with_ground(const std::string& lines) {
  return edit(kRobot, "[bus]\n", "[ground]\n" + lines + "\n[bus]\n");
}

}  // namespace

TEST_CASE("A robot profile's module radius and [ground] friction load, with defaults",
          "[config][ground]") {
  // Absent: the RobotModel defaults.
  const Loaded<RobotModel> plain = load_robot_text(kRobot, "r.toml");
  REQUIRE(plain.ok());
  CHECK(plain.value->module_radius_m == 0.025);
  CHECK(plain.value->friction_along == 0.5);
  CHECK(plain.value->friction_across == 0.5);

  std::string text = edit(kRobot, "module_mass_kg", "module_radius_mm = 20.0\nmodule_mass_kg");
  text = edit(text, "[bus]\n", "[ground]\nfriction_along = 0.3\nfriction_across = 2\n\n[bus]\n");
  const Loaded<RobotModel> given = load_robot_text(text, "r.toml");
  for (const Diagnostic& d : given.diagnostics) INFO(format_diagnostic(d));
  REQUIRE(given.ok());
  CHECK_THAT(given.value->module_radius_m, Catch::Matchers::WithinAbs(0.020, 1e-15));
  CHECK(given.value->friction_along == 0.3);
  CHECK(given.value->friction_across == 2.0);  // an integer is a number

  // Each key of [ground] is optional on its own.
  const Loaded<RobotModel> half = load_robot_text(with_ground("friction_across = 0.9"), "r.toml");
  REQUIRE(half.ok());
  CHECK(half.value->friction_along == 0.5);
  CHECK(half.value->friction_across == 0.9);
}

TEST_CASE("A friction coefficient that is not finite or outside [0.01, 3] is located",
          "[config][ground]") {
  CHECK(robot_errors(with_ground("friction_along = nan")) ==
        Errors{"r.toml:19:18: error: 'friction_along' in [ground] is nan, outside [0.01, 3]"});
  CHECK(robot_errors(with_ground("friction_along = inf")) ==
        Errors{"r.toml:19:18: error: 'friction_along' in [ground] is inf, outside [0.01, 3]"});
  CHECK(robot_errors(with_ground("friction_across = -inf")) ==
        Errors{"r.toml:19:19: error: 'friction_across' in [ground] is -inf, outside [0.01, 3]"});
  CHECK(robot_errors(with_ground("friction_across = 0")) ==
        Errors{"r.toml:19:19: error: 'friction_across' in [ground] is 0, outside [0.01, 3]"});
  CHECK(robot_errors(with_ground("friction_along = 0.3\nfriction_across = 30.0")) ==
        Errors{"r.toml:20:19: error: 'friction_across' in [ground] is 30, outside [0.01, 3]"});
  CHECK(robot_errors(with_ground("friction_along = -0.5")) ==
        Errors{"r.toml:19:18: error: 'friction_along' in [ground] is -0.5, outside [0.01, 3]"});
}

TEST_CASE("A wrong type or unknown key in [ground] is located", "[config][ground]") {
  CHECK(robot_errors(with_ground("friction_along = \"high\"")) ==
        Errors{"r.toml:19:18: error: 'friction_along' in [ground] must be a number, not a string"});
  CHECK(robot_errors(with_ground("friction_along = 0.3\nfriction_acros = 0.9")) ==
        Errors{"r.toml:20:1: error: unknown key 'friction_acros' in [ground] (did you mean "
               "'friction_across'?)"});
  CHECK(robot_errors(
            edit(kRobot, "stop_policy = \"hold\"", "stop_policy = \"hold\"\nground = 0.5")) ==
        Errors{"r.toml:12:10: error: 'ground' in the top level must be a table, not a number"});
  // A misspelt table name is an unknown key of the top level, with the suggestion.
  CHECK(robot_errors(edit(with_ground("friction_along = 0.3"), "[ground]", "[grond]")) ==
        Errors{"r.toml:18:2: error: unknown key 'grond' in the top level (did you mean "
               "'ground'?)"});
}

TEST_CASE("module_footprint_mm is finite, >= 0 and no wider than the module", "[config][ground]") {
  auto footprint = [](const std::string& value) {
    return robot_errors(
        edit(kRobot, "module_mass_kg", "module_footprint_mm = " + value + "\nmodule_mass_kg"));
  };
  CHECK(footprint("nan") == Errors{"r.toml:6:23: error: 'module_footprint_mm' in the top level is "
                                   "nan, outside [0, 1000]"});
  CHECK(footprint("-1.0") == Errors{"r.toml:6:23: error: 'module_footprint_mm' in the top level "
                                    "is -1, outside [0, 1000]"});
  // The default radius is 25 mm: 50 mm across.
  CHECK(footprint("60.0") == Errors{"r.toml:6:23: error: 'module_footprint_mm' is 60 mm, wider "
                                    "than the module (50 mm across, twice module_radius_mm)"});
  const Loaded<RobotModel> given = load_robot_text(
      edit(kRobot, "module_mass_kg", "module_footprint_mm = 0.0\nmodule_mass_kg"), "r.toml");
  REQUIRE(given.ok());
  CHECK(given.value->module_footprint_m == 0.0);  // a round shell on a point
  const Loaded<RobotModel> plain = load_robot_text(kRobot, "r.toml");
  REQUIRE(plain.ok());
  CHECK(plain.value->module_footprint_m == 0.02);
}

TEST_CASE("module_radius_mm is finite, in [5, 500] and at most half the module length",
          "[config][ground]") {
  auto radius = [](const std::string& value) {
    return robot_errors(
        edit(kRobot, "module_mass_kg", "module_radius_mm = " + value + "\nmodule_mass_kg"));
  };
  CHECK(radius("nan") ==
        Errors{"r.toml:6:20: error: 'module_radius_mm' in the top level is nan, outside [5, 500]"});
  CHECK(radius("inf") ==
        Errors{"r.toml:6:20: error: 'module_radius_mm' in the top level is inf, outside [5, 500]"});
  CHECK(radius("2.0") ==
        Errors{"r.toml:6:20: error: 'module_radius_mm' in the top level is 2, outside [5, 500]"});
  CHECK(radius("\"25\"") == Errors{"r.toml:6:20: error: 'module_radius_mm' in the top level must "
                                   "be a number, not a string"});
  // The CMU module's 51 mm diameter written as its radius, on a 57 mm module.
  CHECK(radius("51.0") ==
        Errors{"r.toml:6:20: error: 'module_radius_mm' is 51 mm, more than half of "
               "module_length_mm (57 mm): a module is no wider than it is long (is 51 mm the "
               "diameter?)"});
  CHECK(load_robot_text(edit(kRobot, "module_mass_kg", "module_radius_mm = 28.5\nmodule_mass_kg"),
                        "r.toml")
            .ok());
  // A bad length leaves the radius to its own range check: one error, about the length.
  const std::string bad_length =
      edit(edit(kRobot, "module_length_mm = 57.0", "module_length_mm = 5.0"), "module_mass_kg",
           "module_radius_mm = 51.0\nmodule_mass_kg");
  CHECK(robot_errors(bad_length) ==
        Errors{"r.toml:5:20: error: 'module_length_mm' in the top level is 5, outside [10, 1000]"});
}
