#include "snake/control/actions.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <vector>

using namespace snake;

namespace {

using Args = std::vector<std::string>;

/// The command, or a failed check with the error when there is none.
Command good(std::string_view action, const Args& args = {}) {
  std::string error;
  const std::optional<Command> c = make_command(action, args, error);
  INFO(error);
  REQUIRE(c.has_value());
  CHECK(error.empty());
  return *c;
}

/// The error make_command gives (empty when it built a command).
std::string bad(std::string_view action, const Args& args = {}) {
  std::string error;
  const std::optional<Command> c = make_command(action, args, error);
  CHECK_FALSE(c.has_value());
  return error;
}

}  // namespace

TEST_CASE("The action table has one row per action in enum order", "[control]") {
  const auto table = action_table();
  REQUIRE(table.size() == static_cast<std::size_t>(ActionId::ReplaySeek) + 1);
  std::set<std::string_view> names;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const ActionInfo& row = table[i];
    INFO(row.name);
    CHECK(static_cast<std::size_t>(row.id) == i);
    CHECK(&action_info(row.id) == &row);
    CHECK(names.insert(row.name).second);
    // The usage starts with the name and names the arguments when there are any.
    CHECK(row.usage.substr(0, row.name.size()) == row.name);
    CHECK((row.usage.size() == row.name.size()) == (row.args == ActionArgs::None));
    CHECK_FALSE(row.description.empty());
    CHECK(row.name.find(' ') == std::string_view::npos);
  }
}

TEST_CASE("Every action is found by its name and nothing else is", "[control]") {
  for (const ActionInfo& row : action_table()) CHECK(find_action(row.name) == row.id);
  CHECK(find_action("motion.arm") == ActionId::MotionArm);
  CHECK(find_action("app.quit") == ActionId::AppQuit);
  CHECK_FALSE(find_action("motion"));
  CHECK_FALSE(find_action(""));
  CHECK_FALSE(find_action("Motion.Arm"));
}

TEST_CASE("The argument kinds are those of the operator's vocabulary", "[control]") {
  CHECK(action_info(ActionId::GaitSelect).usage == "gait.select NAME");
  CHECK(action_info(ActionId::GaitSet).args == ActionArgs::ParamValue);
  CHECK(action_info(ActionId::GaitSet).usage == "gait.set AXIS.KEY VALUE");
  CHECK(action_info(ActionId::GaitIncrease).args == ActionArgs::Param);
  CHECK(action_info(ActionId::GaitDecrease).args == ActionArgs::Param);
  CHECK(action_info(ActionId::ServoReboot).args == ActionArgs::ServoId);
  CHECK(action_info(ActionId::RecordMark).args == ActionArgs::Text);
  CHECK(action_info(ActionId::MotionEstop).description ==
        "stop now per the robot's stop policy (hold or limp); latched until motion.clear_fault");
}

TEST_CASE("An action without arguments builds a plain command", "[control]") {
  const Command c = good("motion.arm");
  CHECK(c.action == ActionId::MotionArm);
  CHECK(c.text_view().empty());
  CHECK(c.servo_id == -1);
  CHECK_FALSE(c.held);
  CHECK(bad("motion.arm", {"now"}) == "'motion.arm' takes no arguments");
}

TEST_CASE("An unknown action is an error with a suggestion when it is close", "[control]") {
  CHECK(bad("motion.strat") == "unknown action 'motion.strat' (did you mean 'motion.start'?)");
  CHECK(bad("gait.selct", {"sidewinding"}) ==
        "unknown action 'gait.selct' (did you mean 'gait.select'?)");
  CHECK(bad("fly") == "unknown action 'fly'");
}

TEST_CASE("gait.select takes one name that fits a command", "[control]") {
  const Command c = good("gait.select", {"sidewinding"});
  CHECK(c.action == ActionId::GaitSelect);
  CHECK(c.text_view() == "sidewinding");
  CHECK(bad("gait.select") == "'gait.select' takes NAME");
  CHECK(bad("gait.select", {"a", "b"}) == "'gait.select' takes NAME");
  CHECK(bad("gait.select", {""}) == "'gait.select' NAME must not be empty");
  CHECK(bad("gait.select", {std::string(96, 'g')}) ==
        "'gait.select' NAME is too long (max 95 characters)");
  CHECK(good("gait.select", {std::string(95, 'g')}).text_view().size() == 95);
}

TEST_CASE("gait.set takes a parameter path and a number", "[control]") {
  const Command c = good("gait.set", {"lateral.amplitude_deg", "35.5"});
  CHECK(c.action == ActionId::GaitSet);
  CHECK(c.text_view() == "lateral.amplitude_deg");
  CHECK(c.value == 35.5);
  CHECK(good("gait.set", {"vertical.phase_deg", "-90"}).value == -90.0);
  CHECK(good("gait.set", {"vertical.phase_deg", "1e2"}).value == 100.0);
  CHECK(bad("gait.set", {"lateral.amplitude_deg"}) == "'gait.set' takes AXIS.KEY VALUE");
  CHECK(bad("gait.set") == "'gait.set' takes AXIS.KEY VALUE");
  CHECK(bad("gait.set", {"lateral.amplitude_deg", "fast"}) ==
        "'gait.set' VALUE must be a number, not 'fast'");
  // The whole argument must be the number.
  CHECK(bad("gait.set", {"lateral.amplitude_deg", "35deg"}) ==
        "'gait.set' VALUE must be a number, not '35deg'");
  CHECK(bad("gait.set", {"lateral.amplitude_deg", " 35"}) ==
        "'gait.set' VALUE must be a number, not ' 35'");
  CHECK(bad("gait.set", {"lateral.amplitude_deg", ""}) ==
        "'gait.set' VALUE must be a number, not ''");
  CHECK(bad("gait.set", {"lateral.amplitude_deg", "nan"}) ==
        "'gait.set' VALUE must be a number, not 'nan'");
  CHECK(bad("gait.set", {"lateral.amplitude_deg", "1e999"}) ==
        "'gait.set' VALUE must be a number, not '1e999'");
  // One word is a sequence's own parameter; whether the source has it is checked when it runs.
  CHECK(good("gait.set", {"stair_height_mm", "80"}).text_view() == "stair_height_mm");
  CHECK(bad("gait.set", {"lateral..amplitude_deg", "35"}) ==
        "'gait.set' AXIS.KEY must be a parameter path such as 'lateral.amplitude_deg' (or a "
        "sequence's parameter such as 'stair_height_mm'), not 'lateral..amplitude_deg'");
  CHECK(bad("gait.set", {"lateral amplitude", "35"}) ==
        "'gait.set' AXIS.KEY must be a parameter path such as 'lateral.amplitude_deg' (or a "
        "sequence's parameter such as 'stair_height_mm'), not 'lateral amplitude'");
}

TEST_CASE("gait.increase and gait.decrease take a parameter path only", "[control]") {
  const Command up = good("gait.increase", {"lateral.amplitude_deg"});
  CHECK(up.action == ActionId::GaitIncrease);
  CHECK(up.text_view() == "lateral.amplitude_deg");
  CHECK(good("gait.decrease", {"rear.lateral.phase_deg"}).text_view() == "rear.lateral.phase_deg");
  CHECK(bad("gait.increase") == "'gait.increase' takes AXIS.KEY");
  CHECK(bad("gait.decrease", {"lateral.amplitude_deg", "5"}) == "'gait.decrease' takes AXIS.KEY");
  CHECK(bad("gait.increase", {"lateral."}) ==
        "'gait.increase' AXIS.KEY must be a parameter path such as 'lateral.amplitude_deg' (or a "
        "sequence's parameter such as 'stair_height_mm'), not 'lateral.'");
  CHECK(bad("gait.increase", {"lateral." + std::string(90, 'k')}) ==
        "'gait.increase' AXIS.KEY is too long (max 95 characters)");
}

TEST_CASE("The sequence gates take nothing, sequence.abort takes hold or home", "[control]") {
  CHECK(good("sequence.next", {}).action == ActionId::SequenceNext);
  CHECK(good("sequence.back", {}).action == ActionId::SequenceBack);
  CHECK(good("sequence.pause", {}).action == ActionId::SequencePause);
  CHECK(bad("sequence.next", {"1"}) == "'sequence.next' takes no arguments");
  const Command abort = good("sequence.abort", {});
  CHECK(abort.action == ActionId::SequenceAbort);
  CHECK(abort.text_view() == "hold");
  CHECK(good("sequence.abort", {"home"}).text_view() == "home");
  CHECK(describe_command(good("sequence.abort", {"home"})) == "sequence.abort home");
  CHECK(bad("sequence.abort", {"tail"}) == "'sequence.abort' takes hold or home, not 'tail'");
}

TEST_CASE("servo.reboot takes a servo id from 0 to 252, or none for the selected servo",
          "[control]") {
  CHECK(good("servo.reboot", {"6"}).servo_id == 6);
  CHECK(good("servo.reboot", {"0"}).servo_id == 0);
  CHECK(good("servo.reboot", {"252"}).servo_id == 252);
  // A keymap binds the action without an id: the console fills in the servo under its cursor.
  CHECK(good("servo.reboot").servo_id == -1);
  CHECK(describe_command(good("servo.ping")) == "servo.ping");
  CHECK(describe_command(good("servo.led", {"4"})) == "servo.led 4");
  CHECK(bad("servo.reboot", {"1", "2"}) == "'servo.reboot' takes [ID]");
  for (const char* id : {"253", "-1", "6.5", "six", ""}) {
    CHECK(bad("servo.reboot", {id}) ==
          "'servo.reboot' ID must be a servo id from 0 to 252, not '" + std::string(id) + "'");
  }
}

TEST_CASE("record.mark takes one text that fits a command", "[control]") {
  const Command c = good("record.mark", {"started to slip"});
  CHECK(c.action == ActionId::RecordMark);
  CHECK(c.text_view() == "started to slip");
  CHECK(good("record.mark", {""}).text_view().empty());
  CHECK(bad("record.mark") == "'record.mark' takes TEXT");
  CHECK(bad("record.mark", {"started", "to slip"}) == "'record.mark' takes TEXT");
  CHECK(bad("record.mark", {std::string(96, 'x')}) ==
        "'record.mark' TEXT is too long (max 95 characters)");
}

TEST_CASE("A command's text is truncated to fit and always NUL-terminated", "[control]") {
  Command c;
  c.set_text(std::string(200, 'a'));
  CHECK(c.text_view() == std::string(Command::kTextCapacity - 1, 'a'));
  CHECK(c.text.back() == '\0');
  c.set_text("short");
  CHECK(c.text_view() == "short");
  // A multi-byte character that would not fit whole is left out, not cut in half.
  c.set_text(std::string(94, 'a') + "\xC3\xA9");
  CHECK(c.text_view() == std::string(94, 'a'));
  c.set_text("");
  CHECK(c.text_view().empty());
}

TEST_CASE("A command describes itself as it would be written", "[control]") {
  CHECK(describe_command(good("motion.arm")) == "motion.arm");
  CHECK(describe_command(good("gait.select", {"sidewinding"})) == "gait.select sidewinding");
  CHECK(describe_command(good("gait.set", {"lateral.amplitude_deg", "35"})) ==
        "gait.set lateral.amplitude_deg 35");
  CHECK(describe_command(good("gait.set", {"lateral.amplitude_deg", "35.5"})) ==
        "gait.set lateral.amplitude_deg 35.5");
  CHECK(describe_command(good("gait.set", {"vertical.offset_deg", "0.1"})) ==
        "gait.set vertical.offset_deg 0.1");
  CHECK(describe_command(good("gait.increase", {"lateral.amplitude_deg"})) ==
        "gait.increase lateral.amplitude_deg");
  CHECK(describe_command(good("servo.reboot", {"6"})) == "servo.reboot 6");
  CHECK(describe_command(good("record.mark", {"started to slip"})) ==
        "record.mark started to slip");
}

TEST_CASE("Every action's description reads back through make_command", "[control]") {
  for (const ActionInfo& row : action_table()) {
    Args args;
    switch (row.args) {
      case ActionArgs::None:
        break;
      case ActionArgs::GaitName:
        args = {"rolling"};
        break;
      case ActionArgs::ParamValue:
        args = {"lateral.amplitude_deg", "-12.25"};
        break;
      case ActionArgs::Param:
        args = {"lateral.amplitude_deg"};
        break;
      case ActionArgs::ServoId:
        args = {"12"};
        break;
      case ActionArgs::Text:
        args = {"mark"};
        break;
      case ActionArgs::AbortTo:
        args = {"home"};
        break;
    }
    const Command c = good(row.name, args);
    INFO(row.name);
    CHECK(c.action == row.id);
    std::string expected(row.name);
    for (const std::string& a : args) expected += " " + a;
    CHECK(describe_command(c) == expected);
  }
}
