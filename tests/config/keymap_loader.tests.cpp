// Keymaps: the shipped ones load and can always stop and quit; every mistake in a keymap gets its
// own exact diagnostic at the offending value.

#include "snake/config/keymap_loader.hpp"

#include <catch2/catch.hpp>

#include <map>

#include "diagnostic_text.hpp"
#include "snake/config/file_check.hpp"

using namespace snake;
using namespace snake::testing;

namespace {

const std::string kRoot = SNAKE_SOURCE_DIR;

const std::string kKeymap = R"(schema = 1
name = "test"
description = "a test keymap"

[[bind]]
key = "space"
action = "motion.estop"

[[bind]]
key = "s"
action = "motion.start"

[[bind]]
key = "w"
action = "motion.start"
mode = "hold"

[[bind]]
key = "m"
action = "record.mark"
args = ["slipped here"]

[[bind]]
key = "F2"
action = "gait.set"
args = ["lateral.amplitude_deg", 35]

[[bind]]
key = "q"
action = "app.quit"
)";

const std::string kKeyList =
    "keys are single characters, space, enter, tab, esc, backspace, delete, insert, home, end, "
    "pgup, pgdn, up, down, left, right, f1..f12, ctrl+LETTER";

Errors keymap_errors(const std::string& text) {
  return errors_of(load_keymap_text(text, "k.toml"));
}

Keymap shipped(const std::string& name) {
  const Loaded<Keymap> k = load_keymap_file(kRoot + "/keymaps/" + name + ".toml");
  for (const Diagnostic& d : k.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(k.ok());
  CHECK(k.value->name == name);
  CHECK_FALSE(k.value->description.empty());
  return *k.value;
}

/// The keymap as chord -> "action args (hold)".
std::map<std::string, std::string> table_of(const Keymap& k) {
  std::map<std::string, std::string> out;
  for (const Binding& b : k.bindings) {
    out[b.chord] = b.action_text + (b.mode == BindingMode::Hold ? " (hold)" : "");
  }
  return out;
}

}  // namespace

TEST_CASE("A good keymap loads with its bindings in file order", "[config]") {
  const Loaded<Keymap> k = load_keymap_text(kKeymap, "k.toml");
  for (const Diagnostic& d : k.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(k.ok());
  const Keymap& keymap = *k.value;
  CHECK(keymap.name == "test");
  CHECK(keymap.description == "a test keymap");
  CHECK(keymap.source_path == "k.toml");
  REQUIRE(keymap.bindings.size() == 6);
  const Binding& stop = keymap.bindings[0];
  CHECK(stop.chord == "space");
  CHECK(stop.command.action == ActionId::MotionEstop);
  CHECK(stop.mode == BindingMode::Toggle);
  CHECK(stop.action_text == "motion.estop");
  CHECK(stop.line == 6);
  CHECK(keymap.bindings[3].command.text_view() == "slipped here");
  CHECK(keymap.bindings[3].action_text == "record.mark slipped here");
  const Binding& set = keymap.bindings[4];
  CHECK(set.chord == "f2");
  CHECK(set.command.action == ActionId::GaitSet);
  CHECK(set.command.value == 35.0);
  CHECK(set.action_text == "gait.set lateral.amplitude_deg 35");
  CHECK(set.line == 24);
  CHECK(keymap.bindings[5].line == 29);
  CHECK(keymap.find("F2") == &keymap.bindings[4]);
  CHECK(keymap.chord_for(ActionId::MotionStart) == "s");
}

TEST_CASE("A hold binding sets command.held, a toggle binding does not", "[config]") {
  const Loaded<Keymap> k = load_keymap_text(kKeymap, "k.toml");
  REQUIRE(k.ok());
  const Binding* w = k.value->find("w");
  REQUIRE(w != nullptr);
  CHECK(w->mode == BindingMode::Hold);
  CHECK(w->command.held);
  CHECK(w->command.action == ActionId::MotionStart);
  const Binding* s = k.value->find("s");
  REQUIRE(s != nullptr);
  CHECK(s->mode == BindingMode::Toggle);
  CHECK_FALSE(s->command.held);
}

TEST_CASE("An explicit toggle mode is the default and hold is accepted on any action", "[config]") {
  std::string text = edit(kKeymap, "action = \"motion.start\"\n\n",
                          "action = \"motion.start\"\n"
                          "mode = \"toggle\"\n\n");
  text = edit(text, "args = [\"slipped here\"]", "args = [\"slipped here\"]\nmode = \"hold\"");
  const Loaded<Keymap> k = load_keymap_text(text, "k.toml");
  for (const Diagnostic& d : k.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(k.ok());
  CHECK(k.value->find("s")->mode == BindingMode::Toggle);
  CHECK(k.value->find("m")->mode == BindingMode::Hold);
  CHECK(k.value->find("m")->command.held);
}

TEST_CASE("An unknown key in a binding is an error with a suggestion", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "mode = \"hold\"", "mdoe = \"hold\"")) ==
        Errors{"k.toml:16:1: error: unknown key 'mdoe' in [[bind]] #3 (did you mean 'mode'?)"});
}

TEST_CASE("An unknown key at the top level is an error with a suggestion", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "description", "descripton")) ==
        Errors{"k.toml:3:1: error: unknown key 'descripton' in the top level (did you mean "
               "'description'?)"});
}

TEST_CASE("A chord that is no key is an error at the key listing the keys", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "\"space\"", "\"spacebar\"")) ==
        Errors{"k.toml:6:7: error: 'key' is 'spacebar': not a key; " + kKeyList});
  CHECK(keymap_errors(edit(kKeymap, "\"s\"", "\"alt+s\"")) ==
        Errors{"k.toml:10:7: error: 'key' is 'alt+s': not a key; " + kKeyList});
  CHECK(keymap_errors(edit(kKeymap, "\"s\"", "\"\"")) ==
        Errors{"k.toml:10:7: error: 'key' is '': not a key; " + kKeyList});
}

TEST_CASE("A chord a typo away from a key suggests it", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "\"s\"", "\"ctrl-s\"")) ==
        Errors{"k.toml:10:7: error: 'key' is 'ctrl-s': not a key (did you mean 'ctrl+s'?); " +
               kKeyList});
  CHECK(
      keymap_errors(edit(kKeymap, "\"s\"", "\"^S\"")) ==
      Errors{"k.toml:10:7: error: 'key' is '^S': not a key (did you mean 'ctrl+s'?); " + kKeyList});
  CHECK(keymap_errors(edit(kKeymap, "\"s\"", "\"PageUp\"")) ==
        Errors{"k.toml:10:7: error: 'key' is 'PageUp': not a key (did you mean 'pgup'?); " +
               kKeyList});
}

TEST_CASE("A key that is not a string is an error at it", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "\"s\"", "5")) ==
        Errors{"k.toml:10:7: error: 'key' in [[bind]] #2 must be a string, not an integer"});
}

TEST_CASE("A binding without a key or an action is an error at the binding", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "key = \"s\"\n", "")) ==
        Errors{"k.toml:9:1: error: missing key 'key' in [[bind]] #2"});
  CHECK(keymap_errors(edit(kKeymap, "action = \"motion.start\"\n", "")) ==
        Errors{"k.toml:9:1: error: missing key 'action' in [[bind]] #2"});
}

TEST_CASE("An unknown action in a binding is an error at the action with a suggestion",
          "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "\"motion.start\"", "\"motion.strat\"")) ==
        Errors{"k.toml:11:10: error: unknown action 'motion.strat' (did you mean "
               "'motion.start'?)"});
}

TEST_CASE("Arguments that do not fit the action are make_command's error at the args", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "action = \"motion.start\"\n\n",
                           "action = \"motion.start\"\nargs = [\"now\"]\n\n")) ==
        Errors{"k.toml:12:8: error: 'motion.start' takes no arguments"});
  CHECK(keymap_errors(edit(kKeymap, "35]", "\"wide\"]")) ==
        Errors{"k.toml:26:8: error: 'gait.set' VALUE must be a number, not 'wide'"});
  CHECK(keymap_errors(edit(kKeymap, "35]", "true]")) ==
        Errors{"k.toml:26:34: error: 'args' in [[bind]] #5 holds strings and numbers, not a "
               "boolean"});
}

TEST_CASE("An action missing its arguments is an error at the action", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "args = [\"slipped here\"]\n", "")) ==
        Errors{"k.toml:20:10: error: 'record.mark' takes TEXT"});
}

TEST_CASE("A chord bound twice is an error at the second binding", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "key = \"w\"", "key = \"s\"")) ==
        Errors{"k.toml:14:7: error: key 's' is already bound at line 10"});
}

TEST_CASE("Two spellings of one key are the same key", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "key = \"w\"", "key = \"Space\"")) ==
        Errors{"k.toml:14:7: error: key 'Space' (space) is already bound at line 6"});
  std::string text = edit(kKeymap, "key = \"s\"", "key = \"tab\"");
  text = edit(text, "key = \"w\"", "key = \"ctrl+i\"");
  CHECK(keymap_errors(text) ==
        Errors{"k.toml:14:7: error: key 'ctrl+i' (tab) is already bound at line 10"});
}

TEST_CASE("Upper and lower case letters are different keys", "[config]") {
  const Loaded<Keymap> k = load_keymap_text(edit(kKeymap, "key = \"w\"", "key = \"S\""), "k.toml");
  REQUIRE(k.ok());
  CHECK(k.value->find("S")->command.held);
  CHECK_FALSE(k.value->find("s")->command.held);
}

TEST_CASE("A mode other than toggle or hold is an error at the mode", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "\"hold\"", "\"momentary\"")) ==
        Errors{"k.toml:16:8: error: 'mode' in [[bind]] #3 is 'momentary'; expected one of "
               "'toggle', 'hold'"});
}

TEST_CASE("A keymap without a stop key is an error at its name", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "action = \"motion.estop\"", "action = \"motion.stop\"")) ==
        Errors{"k.toml:2:8: error: keymap binds no key to motion.estop (the stop)"});
}

TEST_CASE("A keymap without a quit key is an error at its name", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "action = \"app.quit\"", "action = \"ui.help\"")) ==
        Errors{"k.toml:2:8: error: keymap binds no key to app.quit"});
}

TEST_CASE("A keymap without a name reports a missing stop at the top of the file", "[config]") {
  std::string text = edit(kKeymap, "name = \"test\"\n", "");
  text = edit(text, "action = \"motion.estop\"", "action = \"motion.stop\"");
  CHECK(keymap_errors(text) ==
        Errors{"k.toml:1:1: error: missing key 'name' in the top level",
               "k.toml:1:1: error: keymap binds no key to motion.estop (the stop)"});
}

TEST_CASE("A stop binding with a bad key is one mistake, one message", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "\"space\"", "\"spacebar\"")).size() == 1);
}

TEST_CASE("A keymap without bindings is one error", "[config]") {
  CHECK(keymap_errors("schema = 1\nname = \"empty\"\n") ==
        Errors{"k.toml:1:1: error: missing key 'bind' in the top level"});
}

TEST_CASE("A keymap without its schema is an error", "[config]") {
  CHECK(keymap_errors(edit(kKeymap, "schema = 1\n", "")) ==
        Errors{"k.toml:1:1: error: missing key 'schema' in the top level"});
}

TEST_CASE("Every keymap problem is reported at once in file order", "[config]") {
  std::string text = edit(kKeymap, "schema = 1", "schema = 2");
  text = edit(text, "description", "descripton");
  text = edit(text, "\"space\"", "\"spacebar\"");
  text = edit(text, "\"motion.start\"", "\"motion.strat\"");
  text = edit(text, "key = \"w\"", "key = \"s\"");
  text = edit(text, "\"hold\"", "\"held\"");
  text = edit(text, "key = \"m\"", "key = \"m\"\nrepeat = true");
  text = edit(text, "35]", "\"wide\"]");
  text = edit(text, "action = \"app.quit\"", "action = \"ui.help\"");
  CHECK(keymap_errors(text) ==
        Errors{
            "k.toml:1:10: error: 'schema' in the top level is 2, outside [1, 1]",
            "k.toml:2:8: error: keymap binds no key to app.quit",
            "k.toml:3:1: error: unknown key 'descripton' in the top level (did you mean "
            "'description'?)",
            "k.toml:6:7: error: 'key' is 'spacebar': not a key; " + kKeyList,
            "k.toml:11:10: error: unknown action 'motion.strat' (did you mean 'motion.start'?)",
            "k.toml:14:7: error: key 's' is already bound at line 10",
            "k.toml:16:8: error: 'mode' in [[bind]] #3 is 'held'; expected one of 'toggle', "
            "'hold'",
            "k.toml:20:1: error: unknown key 'repeat' in [[bind]] #4",
            "k.toml:27:8: error: 'gait.set' VALUE must be a number, not 'wide'",
        });
}

TEST_CASE("check_file (--check) tells a keymap by its bind tables", "[config]") {
  const FileCheck check = check_file(kRoot + "/keymaps/default.toml");
  CHECK(check.kind == FileKind::Keymap);
  CHECK(check.diagnostics.empty());
  CHECK(std::string(file_kind_name(FileKind::Keymap)) == "keymap");
}

TEST_CASE("The shipped keymaps load and bind the stop and quit", "[config]") {
  for (const std::string name : {"default", "vim"}) {
    INFO(name);
    const Keymap k = shipped(name);
    CHECK(k.chord_for(ActionId::MotionEstop) == "space");
    CHECK(k.chord_for(ActionId::AppQuit) == "q");
    CHECK(k.chord_for(ActionId::UiHelp) == "?");
    CHECK(k.chord_for(ActionId::MotionStart) == "s");
    CHECK(k.chord_for(ActionId::MotionArm) == "a");
    for (const Binding& b : k.bindings) {
      INFO(b.chord << " " << b.action_text);
      CHECK(normalise_chord(b.chord) == b.chord);
      // Only movement is worth holding: a held key renews the input lease.
      if (b.mode == BindingMode::Hold) CHECK(b.command.action == ActionId::MotionStart);
    }
  }
}

TEST_CASE("The default keymap binds what the help and footer promise", "[config]") {
  const std::map<std::string, std::string> expected = {
      {"space", "motion.estop"},
      {"x", "motion.stop"},
      {"a", "motion.arm"},
      {"A", "motion.disarm"},
      {"c", "motion.clear_fault"},
      {"h", "motion.home"},
      {"s", "motion.start"},
      {"w", "motion.start (hold)"},
      {"g", "ui.gait_picker"},
      {"n", "gait.next"},
      {"p", "gait.prev"},
      {"up", "ui.param_prev"},
      {"down", "ui.param_next"},
      {"+", "ui.param_increase"},
      {"=", "ui.param_increase"},
      {"-", "ui.param_decrease"},
      {"left", "steer.left"},
      {"right", "steer.right"},
      {"0", "steer.center"},
      {"r", "gait.reverse"},
      {">", "gait.faster"},
      {"<", "gait.slower"},
      {"o", "body.swap_axes"},
      {"m", "ui.mark"},
      {"M", "record.mark mark"},
      {"pgup", "ui.scroll_up"},
      {"pgdn", "ui.scroll_down"},
      {"?", "ui.help"},
      {"q", "app.quit"},
      {"[", "ui.servo_prev"},
      {"]", "ui.servo_next"},
      {"i", "ui.servo_detail"},
      {"b", "servo.reboot"},
      {"t", "servo.torque"},
      {"l", "servo.led"},
      {"P", "servo.ping"},
      {"L", "ui.log"},
      {"S", "gait.save"},
  };
  CHECK(table_of(shipped("default")) == expected);
}

TEST_CASE("The vim keymap moves the cursor with hjkl and steers with H and L", "[config]") {
  const std::map<std::string, std::string> table = table_of(shipped("vim"));
  CHECK(table.at("j") == "ui.param_next");
  CHECK(table.at("k") == "ui.param_prev");
  CHECK(table.at("h") == "ui.param_decrease");
  CHECK(table.at("l") == "ui.param_increase");
  CHECK(table.at("H") == "steer.left");
  CHECK(table.at("L") == "steer.right");
  CHECK(table.at("space") == "motion.estop");
  CHECK(table.at("x") == "motion.stop");
  CHECK(table.at("w") == "motion.start (hold)");
  CHECK(table.at("q") == "app.quit");
}
