// Scripts for repeatable runs: a good one loads step by step, and every mistake gets its own exact
// diagnostic at the offending value.

#include "snake/config/script_loader.hpp"

#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <utility>
#include <vector>

#include "diagnostic_text.hpp"
#include "snake/config/file_check.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/config/robot_loader.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

const std::string kScript = R"(schema = 1
description = "a test run"

[[step]]
at_s = 0
action = "gait.select"
args = ["sidewinding"]

[[step]]
at_s = 0.5
action = "motion.start"

[[step]]
at_s = 4
action = "gait.set"
args = ["lateral.amplitude_deg", 35.5]

[[step]]
at_s = 10
action = "motion.stop"
)";

/// A script file in the temp folder, removed at the end.
struct TempScript {
  std::string path;
  explicit TempScript(const std::string& text) {
    path = std::filesystem::temp_directory_path() /
           ("snake-script-" + std::to_string(::getpid()) + ".toml");
    std::ofstream(path) << text;
  }
  ~TempScript() { std::remove(path.c_str()); }
};

Errors script_errors(const std::string& text) {
  return errors_of(load_script_text(text, "s.toml"));
}

}  // namespace

TEST_CASE("A good script loads with its steps in file order", "[config]") {
  const Loaded<Script> s = load_script_text(kScript, "s.toml");
  for (const Diagnostic& d : s.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(s.ok());
  const Script& script = *s.value;
  CHECK(script.description == "a test run");
  REQUIRE(script.steps.size() == 4);
  CHECK(script.steps[0].at_s == 0.0);
  CHECK(script.steps[0].command.action == ActionId::GaitSelect);
  CHECK(script.steps[0].command.text_view() == "sidewinding");
  CHECK(script.steps[0].line == 7);
  CHECK(script.steps[1].at_s == 0.5);
  CHECK(script.steps[1].command.action == ActionId::MotionStart);
  CHECK(script.steps[1].line == 11);
  CHECK(script.steps[2].command.action == ActionId::GaitSet);
  CHECK(script.steps[2].command.text_view() == "lateral.amplitude_deg");
  CHECK(script.steps[2].command.value == 35.5);
  CHECK(describe_command(script.steps[2].command) == "gait.set lateral.amplitude_deg 35.5");
  CHECK(script.steps[3].command.action == ActionId::MotionStop);
  CHECK(script.end_s() == 10.0);
}

TEST_CASE("Numbers in args read as their shortest text", "[config]") {
  const Loaded<Script> s =
      load_script_text(edit(kScript, "35.5]",
                            "35]\n\n[[step]]\nat_s = 5\naction = \"servo.reboot\""
                            "\nargs = [6]"),
                       "s.toml");
  REQUIRE(s.ok());
  CHECK(describe_command(s.value->steps[2].command) == "gait.set lateral.amplitude_deg 35");
  CHECK(s.value->steps[3].command.servo_id == 6);
}

TEST_CASE("Steps at the same time keep their file order", "[config]") {
  const Loaded<Script> s = load_script_text(edit(kScript, "at_s = 0.5", "at_s = 0"), "s.toml");
  REQUIRE(s.ok());
  CHECK(s.value->steps[0].command.action == ActionId::GaitSelect);
  CHECK(s.value->steps[1].command.action == ActionId::MotionStart);
}

TEST_CASE("A script without steps ends at 0 s", "[config]") {
  CHECK(Script{}.end_s() == 0.0);
}

TEST_CASE("A misspelt key in a step is unknown with a suggestion", "[config]") {
  CHECK(script_errors(edit(kScript, "args = [\"sidewinding\"]", "arg = [\"sidewinding\"]")) ==
        Errors{"s.toml:6:10: error: 'gait.select' takes NAME",
               "s.toml:7:1: error: unknown key 'arg' in [[step]] #1 (did you mean 'args'?)"});
}

TEST_CASE("An unknown action is an error at the action with a suggestion", "[config]") {
  CHECK(script_errors(edit(kScript, "\"motion.start\"", "\"motion.strat\"")) ==
        Errors{"s.toml:11:10: error: unknown action 'motion.strat' (did you mean "
               "'motion.start'?)"});
}

TEST_CASE("A wrong number of arguments is an error at the args", "[config]") {
  CHECK(script_errors(edit(kScript, "args = [\"lateral.amplitude_deg\", 35.5]",
                           "args = [\"lateral.amplitude_deg\"]")) ==
        Errors{"s.toml:16:8: error: 'gait.set' takes AXIS.KEY VALUE"});
}

TEST_CASE("A value that is not a number is an error at the args", "[config]") {
  CHECK(script_errors(edit(kScript, "35.5]", "\"fast\"]")) ==
        Errors{"s.toml:16:8: error: 'gait.set' VALUE must be a number, not 'fast'"});
}

TEST_CASE("An argument that is neither text nor a number is an error at it", "[config]") {
  CHECK(script_errors(edit(kScript, "35.5]", "true]")) ==
        Errors{"s.toml:16:34: error: 'args' in [[step]] #3 holds strings and numbers, not a "
               "boolean"});
}

TEST_CASE("Steps going back in time are an error at the later step", "[config]") {
  CHECK(script_errors(edit(kScript, "at_s = 10", "at_s = 2")) ==
        Errors{"s.toml:19:8: error: steps must be in time order: 2 s comes after 4 s"});
}

TEST_CASE("A negative time is an error at the time", "[config]") {
  CHECK(script_errors(edit(kScript, "at_s = 0\n", "at_s = -1\n")) ==
        Errors{"s.toml:5:8: error: 'at_s' in [[step]] #1 must be 0 or more, not -1"});
}

TEST_CASE("A step without an action or time is an error at the step", "[config]") {
  CHECK(script_errors(edit(kScript, "action = \"motion.start\"\n", "")) ==
        Errors{"s.toml:9:1: error: missing key 'action' in [[step]] #2"});
  CHECK(script_errors(edit(kScript, "at_s = 0.5\n", "")) ==
        Errors{"s.toml:9:1: error: missing key 'at_s' in [[step]] #2"});
}

TEST_CASE("A script without its schema is an error", "[config]") {
  CHECK(script_errors(edit(kScript, "schema = 1\n", "")) ==
        Errors{"s.toml:1:1: error: missing key 'schema' in the top level"});
}

TEST_CASE("Every script problem is reported at once in file order", "[config]") {
  std::string text = edit(kScript, "schema = 1", "schema = 2");
  text = edit(text, "description", "descripton");
  text = edit(text, "\"gait.select\"", "\"gait.selct\"");
  text = edit(text, "at_s = 0.5", "at_s = 0.5\nrepeat = 3");
  text = edit(text, "35.5]", "\"wide\"]");
  text = edit(text, "at_s = 10", "at_s = 3");
  CHECK(script_errors(text) ==
        Errors{
            "s.toml:1:10: error: 'schema' in the top level is 2, outside [1, 1]",
            "s.toml:2:1: error: unknown key 'descripton' in the top level (did you mean "
            "'description'?)",
            "s.toml:6:10: error: unknown action 'gait.selct' (did you mean 'gait.select'?)",
            "s.toml:11:1: error: unknown key 'repeat' in [[step]] #2",
            "s.toml:17:8: error: 'gait.set' VALUE must be a number, not 'wide'",
            "s.toml:20:8: error: steps must be in time order: 3 s comes after 4 s",
        });
}

TEST_CASE("The example script loads and passes --check as a script", "[config]") {
  const std::string path = std::string(SNAKE_SOURCE_DIR) + "/tests/data/sidewinding_script.toml";
  const Loaded<Script> s = load_script_file(path);
  for (const Diagnostic& d : s.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(s.ok());
  const Script& script = *s.value;
  REQUIRE(script.steps.size() == 6);
  const std::vector<std::string> expected = {
      "gait.select sidewinding",
      "motion.arm",
      "motion.start",
      "gait.set lateral.amplitude_deg 35",
      "record.mark amplitude 35 deg reached",
      "motion.stop",
  };
  const std::vector<double> times = {0.0, 0.0, 0.5, 4.0, 6.0, 10.0};
  for (std::size_t i = 0; i < script.steps.size(); ++i) {
    CHECK(describe_command(script.steps[i].command) == expected[i]);
    CHECK(script.steps[i].at_s == times[i]);
  }
  CHECK(script.end_s() == 10.0);

  const FileCheck check = check_file(path);
  CHECK(check.kind == FileKind::Script);
  CHECK(check.diagnostics.empty());
  CHECK(std::string(file_kind_name(FileKind::Script)) == "script");
}

namespace {

/// The shipped gaits: what a run's --gaits holds by default.
const GaitLibrary& shipped_gaits() {
  static const Loaded<GaitLibrary> lib = load_gait_dir(std::string(SNAKE_SOURCE_DIR) + "/gaits");
  REQUIRE(lib.ok());
  return *lib.value;
}

/// The shipped robot: 16 servos, ids 1 to 16.
const RobotModel& shipped_robot() {
  static const Loaded<RobotModel> robot =
      load_robot_file(std::string(SNAKE_SOURCE_DIR) + "/robots/snake16.toml");
  REQUIRE(robot.ok());
  return *robot.value;
}

/// The run a script drives by default: the shipped gaits and robot, from the default gait.
RunTarget shipped_run(std::string first_gait = "") {
  return {&shipped_gaits(), &shipped_robot(), std::move(first_gait)};
}

Errors checked_against(const std::string& text, const RunTarget& target) {
  const Loaded<Script> s = load_script_text(text, "s.toml");
  for (const Diagnostic& d : s.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(s.ok());
  return messages(check_script_against(*s.value, target, "s.toml"));
}

Errors checked_against_gaits(const std::string& text) {
  return checked_against(text, shipped_run());
}

/// A script of one step per entry: {action, args as TOML}, all at 0 s. Step i's args are on line
/// 5 + 4 * i (the action on line 4 + 4 * i).
std::string steps(const std::vector<std::pair<std::string, std::string>>& list) {
  std::string text = "schema = 1\n";
  for (const auto& [action, args] : list) {
    text += "[[step]]\nat_s = 0\naction = \"" + action + "\"\nargs = [" + args + "]\n";
  }
  return text;
}

}  // namespace

TEST_CASE("A script's gaits, parameters and values are checked against the gait library",
          "[config]") {
  CHECK(checked_against_gaits(kScript).empty());
  CHECK(checked_against_gaits(edit(kScript, "[\"sidewinding\"]", "[\"sidewinder\"]")) ==
        Errors{"s.toml:7:8: error: no gait named 'sidewinder' (did you mean 'sidewinding'?)"});
  CHECK(checked_against_gaits(
            edit(kScript, "\"lateral.amplitude_deg\"", "\"lateral.amplitud_deg\"")) ==
        Errors{"s.toml:16:8: error: gait 'sidewinding' (selected at line 7) has no parameter "
               "'lateral.amplitud_deg' (did you mean 'lateral.amplitude_deg'?)"});
  // Finite but far outside the range: refused, not silently clamped.
  CHECK(checked_against_gaits(edit(kScript, "35.5", "1e308")) ==
        Errors{"s.toml:16:8: error: 'gait.set lateral.amplitude_deg' value 1e+308 is outside "
               "[0, 60], the range of gait 'sidewinding' (selected at line 7)"});
  CHECK(checked_against_gaits(edit(kScript, "35.5", "-0.5")).size() == 1);
}

TEST_CASE("gait.set values are checked against the range of the gait in effect at that step",
          "[config]") {
  // 35 is within sidewinding's [0, 60] and another gait's [0, 90], but rolling's range is
  // [0, 30]: the run would clamp it, so --check refuses it.
  CHECK(checked_against_gaits(edit(kScript, "[\"sidewinding\"]", "[\"rolling\"]")) ==
        Errors{"s.toml:16:8: error: 'gait.set lateral.amplitude_deg' value 35.5 is outside "
               "[0, 30], the range of gait 'rolling' (selected at line 7)"});
  CHECK(checked_against_gaits(edit(kScript, "35.5", "90")) ==
        Errors{"s.toml:16:8: error: 'gait.set lateral.amplitude_deg' value 90 is outside "
               "[0, 60], the range of gait 'sidewinding' (selected at line 7)"});
}

TEST_CASE(
    "Parameter paths are those of the gait in effect, following gait.select, gait.next and "
    "gait.prev in order",
    "[config]") {
  // Without a gait.select the run starts with its default gait, sidewinding.
  CHECK(checked_against_gaits(steps({{"gait.set", "\"corner_bend.angle_deg\", 10"}})) ==
        Errors{"s.toml:5:8: error: gait 'sidewinding' (the run's first gait) has no parameter "
               "'corner_bend.angle_deg' (gait 'corner_bend' has it: select it first)"});
  CHECK(checked_against_gaits(steps({{"gait.select", "\"corner_bend\""},
                                     {"gait.set", "\"corner_bend.angle_deg\", 10"}}))
            .empty());
  // The library in name order: corner_bend, double_linear_progression, ..., sidewinding,
  // slithering; next and prev wrap around as the control loop's do.
  CHECK(checked_against_gaits(steps({{"gait.select", "\"corner_bend\""},
                                     {"gait.next", ""},
                                     {"gait.increase", "\"corner_bend.angle_deg\""}})) ==
        Errors{"s.toml:13:8: error: gait 'double_linear_progression' (reached by gait.next at "
               "line 9) has no parameter 'corner_bend.angle_deg' (gait 'corner_bend' has it: "
               "select it first)"});
  CHECK(checked_against_gaits(steps({{"gait.select", "\"slithering\""},
                                     {"gait.next", ""},
                                     {"gait.decrease", "\"corner_bend.angle_deg\""}}))
            .empty());
  CHECK(checked_against_gaits(steps({{"gait.select", "\"corner_bend\""},
                                     {"gait.prev", ""},
                                     {"gait.set", "\"lateral.amplitude_scale_head\", -1"}})) ==
        Errors{"s.toml:13:8: error: 'gait.set lateral.amplitude_scale_head' value -1 is outside "
               "[0, 1], the range of gait 'slithering' (reached by gait.prev at line 9)"});
}

TEST_CASE("A script starts from the run's --gait", "[config]") {
  const std::string text = steps({{"gait.set", "\"lateral.amplitude_deg\", 45"}});
  CHECK(checked_against(text, shipped_run()).empty());
  CHECK(checked_against(text, shipped_run("rolling")) ==
        Errors{"s.toml:5:8: error: 'gait.set lateral.amplitude_deg' value 45 is outside [0, 30], "
               "the range of gait 'rolling' (selected by --gait)"});
}

TEST_CASE("After a gait.select of an unknown gait, only that step is an error", "[config]") {
  CHECK(checked_against_gaits(steps({{"gait.select", "\"rollin\""},
                                     {"gait.set", "\"corner_bend.angle_deg\", 10"},
                                     {"gait.next", ""},
                                     {"gait.set", "\"corner_bend.angle_deg\", 10"}})) ==
        Errors{"s.toml:5:8: error: no gait named 'rollin' (did you mean 'rolling'?)"});
}

TEST_CASE("gait.increase and gait.decrease name existing parameters", "[config]") {
  const std::string text =
      "schema = 1\n[[step]]\nat_s = 0\naction = \"gait.increase\"\nargs = [\"lateral.offset\"]\n";
  CHECK(checked_against_gaits(text) ==
        Errors{"s.toml:5:8: error: gait 'sidewinding' (the run's first gait) has no parameter "
               "'lateral.offset' (did you mean 'lateral.offset_deg'?)"});
}

TEST_CASE("A script's servo ids are those of the robot", "[config]") {
  CHECK(checked_against_gaits(steps({{"servo.reboot", "16"}})).empty());
  CHECK(checked_against_gaits(steps({{"servo.reboot", "17"}, {"servo.reboot", "0"}})) ==
        Errors{"s.toml:5:8: error: 'servo.reboot 17': robot 'snake16' has no servo with id 17 "
               "(its ids: 1-16)",
               "s.toml:9:8: error: 'servo.reboot 0': robot 'snake16' has no servo with id 0 (its "
               "ids: 1-16)"});
  // Without a robot to check against, any id the protocol allows passes.
  CHECK(checked_against(steps({{"servo.reboot", "17"}}), {&shipped_gaits(), nullptr, ""}).empty());
}

TEST_CASE("A servo action in a script names its servo: a script has no selected servo",
          "[config]") {
  // The console's servo cursor acts on the selected servo; a step without an ID could only be
  // built in code (the loader asks for one), and the check still refuses it.
  Script script;
  Script::Step step;
  step.command.action = ActionId::ServoReboot;
  step.command.servo_id = -1;
  step.line = 3;
  step.column = 8;
  script.steps.push_back(step);
  CHECK(messages(check_script_against(script, shipped_run(), "s.toml")) ==
        Errors{"s.toml:3:8: error: 'servo.reboot' needs a servo ID in a script (only the console "
               "has a selected servo)"});
}

TEST_CASE("Actions only the console can do are errors in a script, at the action", "[config]") {
  CHECK(script_errors(edit(kScript, "\"motion.start\"", "\"ui.help\"")) ==
        Errors{"s.toml:11:10: error: 'ui.help' is the console's own action: a script cannot use "
               "it (it changes only what the screen shows)"});
  CHECK(script_errors(steps({{"ui.param_next", ""}, {"ui.gait_picker", ""}})).size() == 2);
  CHECK(script_errors(steps({{"gait.save", ""}})) ==
        Errors{"s.toml:4:10: error: 'gait.save' is the console's own action: a script cannot use "
               "it (save a tuned gait from the console)"});
  // A misspelt ui action is still an unknown one.
  CHECK(script_errors(steps({{"ui.hlep", ""}})) ==
        Errors{"s.toml:4:10: error: unknown action 'ui.hlep' (did you mean 'ui.help'?)"});
}

TEST_CASE("check_file (--check) of a script checks it against the run it would drive", "[config]") {
  TempScript file(edit(kScript, "35.5", "500"));
  const FileCheck alone = check_file(file.path);
  CHECK(alone.kind == FileKind::Script);
  CHECK(alone.diagnostics.empty());
  const FileCheck with_gaits = check_file(file.path, shipped_run());
  CHECK(with_gaits.kind == FileKind::Script);
  CHECK(messages(with_gaits.diagnostics) ==
        Errors{file.path +
               ":16:8: error: 'gait.set lateral.amplitude_deg' value 500 is outside [0, 60], the "
               "range of gait 'sidewinding' (selected at line 7)"});

  TempScript servo(steps({{"servo.reboot", "40"}}));
  CHECK(messages(check_file(servo.path, shipped_run()).diagnostics) ==
        Errors{servo.path +
               ":5:8: error: 'servo.reboot 40': robot 'snake16' has no servo with id 40 (its "
               "ids: 1-16)"});
}
