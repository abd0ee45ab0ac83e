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
      {"J", "ui.input_tester"},
      {"S", "gait.save"},
      {"enter", "sequence.next"},
      {"backspace", "sequence.back"},
      {"f", "sequence.pause"},
      {"X", "sequence.abort hold"},
      {"}", "servo.jog_up"},
      {"{", "servo.jog_down"},
      {"T", "ui.teach"},
      {"W", "ui.world"},
      {"G", "ui.plot"},
      {"y", "ui.plot_signal"},
      {"Y", "ui.plot_scale"},
      {"U", "ui.plot_span"},
      {"z", "replay.play_pause"},
      {",", "replay.step_back"},
      {".", "replay.step_forward"},
      {"(", "replay.slower"},
      {")", "replay.faster"},
      {"u", "replay.rewind"},
      {"d", "replay.skip"},
      {"E", "replay.prev_event"},
      {"e", "replay.next_event"},
      {"/", "replay.seek"},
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
  CHECK(table.at("W") == "ui.world");
}

// --- The [gamepad] part ---------------------------------------------------------------------

namespace {

const std::string kPadKeymap = R"(schema = 1
name = "pad"

[[bind]]
key = "space"
action = "motion.estop"

[[bind]]
key = "q"
action = "app.quit"

[gamepad]
deadman = "leftshoulder"
modifier = "rightshoulder"

[[gamepad.button]]
button = "a"
action = "motion.start"

[[gamepad.button]]
button = "b"
action = "motion.estop"

[[gamepad.button]]
button = "dpup"
action = "ui.param_prev"

[[gamepad.button]]
button = "dpup"
action = "ui.param_increase"
layer = "modifier"

[[gamepad.button]]
raw_button = 9
action = "gait.set"
args = ["lateral.amplitude_deg", 35]
layer = "both"

[[gamepad.axis]]
axis = "leftx"
control = "steer"

[[gamepad.axis]]
raw_axis = 4
control = "speed"
deadzone = 0.2
scale = 2
expo = 0.5
invert = true
layer = "modifier"
)";

Errors pad_errors(const std::string& text) {
  return errors_of(load_keymap_text(text, "k.toml"));
}

PadInput pad_button(PadButton b) {
  return {PadInput::Kind::Button, static_cast<int>(b)};
}

}  // namespace

TEST_CASE("A keymap without a [gamepad] part has none", "[config][gamepad]") {
  const Loaded<Keymap> k = load_keymap_text(kKeymap, "k.toml");
  REQUIRE(k.ok());
  CHECK_FALSE(k.value->gamepad.present);
  CHECK(k.value->gamepad.buttons.empty());
}

TEST_CASE("A [gamepad] part loads its buttons and axes, named and raw", "[config][gamepad]") {
  const Loaded<Keymap> k = load_keymap_text(kPadKeymap, "k.toml");
  for (const Diagnostic& d : k.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(k.ok());
  const GamepadMapping& g = k.value->gamepad;
  CHECK(g.present);
  CHECK(g.deadman == pad_button(PadButton::LeftShoulder));
  CHECK(g.modifier == pad_button(PadButton::RightShoulder));
  REQUIRE(g.buttons.size() == 5);
  CHECK(g.buttons[0].input == pad_button(PadButton::A));
  CHECK(g.buttons[0].command.action == ActionId::MotionStart);
  CHECK(g.buttons[0].layer == PadLayer::Base);
  CHECK(g.buttons[0].line == 17);
  // The stop acts in every layer, though the entry said nothing of layers.
  CHECK(g.buttons[1].command.action == ActionId::MotionEstop);
  CHECK(g.buttons[1].layer == PadLayer::Both);
  CHECK(g.buttons[3].layer == PadLayer::Modifier);
  CHECK(g.buttons[3].command.action == ActionId::UiParamIncrease);
  const PadButtonBinding& raw = g.buttons[4];
  CHECK(raw.input == PadInput{PadInput::Kind::RawButton, 9});
  CHECK(raw.layer == PadLayer::Both);
  CHECK(raw.command.action == ActionId::GaitSet);
  CHECK(raw.command.value == 35.0);
  CHECK(raw.action_text == "gait.set lateral.amplitude_deg 35");
  CHECK(raw.line == 34);

  REQUIRE(g.axes.size() == 2);
  const PadAxisBinding& steer = g.axes[0];
  CHECK(steer.input == PadInput{PadInput::Kind::Axis, static_cast<int>(PadAxis::LeftX)});
  CHECK(steer.control == AxisControl::Steer);
  CHECK(steer.deadzone == 0.1);  // the defaults
  CHECK(steer.scale == 1.0);
  CHECK(steer.expo == 0.0);
  CHECK_FALSE(steer.invert);
  CHECK(steer.layer == PadLayer::Base);
  CHECK(steer.line == 40);
  const PadAxisBinding& speed = g.axes[1];
  CHECK(speed.input == PadInput{PadInput::Kind::RawAxis, 4});
  CHECK(speed.control == AxisControl::Speed);
  CHECK(speed.deadzone == 0.2);
  CHECK(speed.scale == 2.0);
  CHECK(speed.expo == 0.5);
  CHECK(speed.invert);
  CHECK(speed.layer == PadLayer::Modifier);
}

TEST_CASE("The deadman and modifier may be raw button indices, triggers by either name",
          "[config][gamepad]") {
  std::string text = edit(kPadKeymap, "deadman = \"leftshoulder\"", "deadman = 4");
  text = edit(text, "axis = \"leftx\"", "axis = \"triggerleft\"");
  const Loaded<Keymap> k = load_keymap_text(text, "k.toml");
  for (const Diagnostic& d : k.diagnostics) UNSCOPED_INFO(format_diagnostic(d));
  REQUIRE(k.ok());
  CHECK(k.value->gamepad.deadman == PadInput{PadInput::Kind::RawButton, 4});
  CHECK(k.value->gamepad.axes[0].input ==
        PadInput{PadInput::Kind::Axis, static_cast<int>(PadAxis::TriggerLeft)});
}

TEST_CASE("An unknown key in the [gamepad] part is an error with a suggestion",
          "[config][gamepad]") {
  CHECK(pad_errors(edit(kPadKeymap, "modifier =", "modifer =")) ==
        Errors{"k.toml:14:1: error: unknown key 'modifer' in [gamepad] (did you mean "
               "'modifier'?)",
               "k.toml:31:9: error: 'layer' in [[gamepad.button]] #4 is 'modifier' but [gamepad] "
               "has no 'modifier' button",
               "k.toml:50:9: error: 'layer' in [[gamepad.axis]] #2 is 'modifier' but [gamepad] "
               "has no 'modifier' button"});
  CHECK(pad_errors(edit(kPadKeymap, "expo = 0.5", "exp = 0.5")) ==
        Errors{"k.toml:48:1: error: unknown key 'exp' in [[gamepad.axis]] #2 (did you mean "
               "'expo'?)"});
  CHECK(pad_errors(edit(kPadKeymap, "button = \"a\"", "buton = \"a\"")) ==
        Errors{"k.toml:16:1: error: missing key 'button' (or 'raw_button') in [[gamepad.button]] "
               "#1",
               "k.toml:17:1: error: unknown key 'buton' in [[gamepad.button]] #1 (did you mean "
               "'button'?)"});
}

TEST_CASE("A name that is no button or axis is an error with a suggestion and the list",
          "[config][gamepad]") {
  const std::string buttons =
      "buttons are a, b, x, y, back, guide, start, leftstick, rightstick, leftshoulder, "
      "rightshoulder, dpup, dpdown, dpleft, dpright, misc1, paddle1, paddle2, paddle3, paddle4, "
      "touchpad";
  CHECK(pad_errors(edit(kPadKeymap, "\"dpup\"", "\"dup\"")) ==
        Errors{"k.toml:25:10: error: 'button' in [[gamepad.button]] #3 is 'dup': not a button "
               "(did you mean 'dpup'?); " +
               buttons});
  // What the pads print on their buttons suggests SDL's name.
  CHECK(pad_errors(edit(kPadKeymap, "deadman = \"leftshoulder\"", "deadman = \"L1\"")) ==
        Errors{"k.toml:13:11: error: 'deadman' in [gamepad] is 'L1': not a button (did you mean "
               "'leftshoulder'?); " +
               buttons});
  CHECK(pad_errors(edit(kPadKeymap, "\"b\"", "\"circle\"")) ==
        Errors{"k.toml:21:10: error: 'button' in [[gamepad.button]] #2 is 'circle': not a button "
               "(did you mean 'b'?); " +
               buttons});
  CHECK(pad_errors(edit(kPadKeymap, "deadman = \"leftshoulder\"", "deadman = \"zz\"")) ==
        Errors{"k.toml:13:11: error: 'deadman' in [gamepad] is 'zz': not a button; " + buttons});
  CHECK(pad_errors(edit(kPadKeymap, "\"leftx\"", "\"leftz\"")) ==
        Errors{"k.toml:40:8: error: 'axis' in [[gamepad.axis]] #1 is 'leftz': not an axis (did "
               "you mean 'leftx'?); axes are leftx, lefty, rightx, righty, lefttrigger, "
               "righttrigger"});
  CHECK(pad_errors(edit(kPadKeymap, "button = \"a\"", "button = \"lefty\"")) ==
        Errors{"k.toml:17:10: error: 'button' in [[gamepad.button]] #1 is 'lefty': an axis, not a "
               "button (bind axes in [[gamepad.axis]])"});
  CHECK(pad_errors(edit(kPadKeymap, "axis = \"leftx\"", "axis = \"a\"")) ==
        Errors{"k.toml:40:8: error: 'axis' in [[gamepad.axis]] #1 is 'a': a button, not an axis "
               "(bind buttons in [[gamepad.button]])"});
}

TEST_CASE("A button bound twice in one layer is an error at the second", "[config][gamepad]") {
  CHECK(pad_errors(edit(kPadKeymap, "layer = \"modifier\"\n\n[[gamepad.button]]",
                        "\n\n[[gamepad.button]]")) ==
        Errors{"k.toml:29:10: error: button 'dpup' is already bound in the base layer at line 25"});
  // "both" overlaps either layer.
  CHECK(pad_errors(edit(kPadKeymap, "raw_button = 9", "button = \"dpup\"")) ==
        Errors{"k.toml:34:10: error: button 'dpup' is already bound in the base layer at line 25"});
  // The stop is in both layers: nothing else may share its button.
  CHECK(pad_errors(edit(kPadKeymap, "raw_button = 9", "button = \"b\"")) ==
        Errors{"k.toml:34:10: error: button 'b' is already bound in both layers at line 21"});
  // Raw indices and axes too.
  // leftx in the base layer and in the modifier layer: fine.
  CHECK(load_keymap_text(edit(kPadKeymap, "raw_axis = 4", "axis = \"leftx\""), "k.toml").ok());
  CHECK(
      pad_errors(edit(edit(kPadKeymap, "raw_axis = 4", "axis = \"leftx\""),
                      "invert = true\nlayer = \"modifier\"", "invert = true\nlayer = \"both\"")) ==
      Errors{"k.toml:44:8: error: axis 'leftx' is already bound in the base layer at line 40"});
}

TEST_CASE("The deadman and the modifier cannot act or be one button", "[config][gamepad]") {
  CHECK(pad_errors(edit(kPadKeymap, "button = \"a\"", "button = \"leftshoulder\"")) ==
        Errors{"k.toml:17:10: error: button 'leftshoulder' is the deadman in [gamepad]: it cannot "
               "also act"});
  CHECK(
      pad_errors(edit(kPadKeymap, "modifier = \"rightshoulder\"", "modifier = \"leftshoulder\"")) ==
      Errors{"k.toml:14:12: error: the modifier is the deadman's button: give it its own"});
  CHECK(pad_errors(edit(kPadKeymap, "deadman = \"leftshoulder\"\n", "")) ==
        Errors{"k.toml:12:1: error: missing key 'deadman' in [gamepad] (the button that must be "
               "held for motion while the pad leads)"});
}

TEST_CASE("An input given by name and index, or by neither, is an error", "[config][gamepad]") {
  CHECK(pad_errors(edit(kPadKeymap, "button = \"a\"", "button = \"a\"\nraw_button = 2")) ==
        Errors{"k.toml:18:14: error: give 'button' or 'raw_button' in [[gamepad.button]] #1, not "
               "both"});
  CHECK(pad_errors(edit(kPadKeymap, "raw_axis = 4\n", "")) ==
        Errors{"k.toml:43:1: error: missing key 'axis' (or 'raw_axis') in [[gamepad.axis]] #2"});
  CHECK(pad_errors(edit(kPadKeymap, "raw_button = 9", "raw_button = 128")) ==
        Errors{"k.toml:34:14: error: 'raw_button' in [[gamepad.button]] #5 is 128, outside [0, "
               "127]"});
  CHECK(pad_errors(edit(kPadKeymap, "raw_axis = 4", "raw_axis = -1")) ==
        Errors{"k.toml:44:12: error: 'raw_axis' in [[gamepad.axis]] #2 is -1, outside [0, 63]"});
  CHECK(pad_errors(edit(kPadKeymap, "deadman = \"leftshoulder\"", "deadman = 200")) ==
        Errors{"k.toml:13:11: error: 'deadman' in [gamepad] is 200: a raw button index is 0..127"});
  CHECK(pad_errors(edit(kPadKeymap, "deadman = \"leftshoulder\"", "deadman = true")) ==
        Errors{"k.toml:13:11: error: 'deadman' in [gamepad] must be a button's name or a raw "
               "button index"});
}

TEST_CASE("Gamepad bindings check their actions, layers and controls", "[config][gamepad]") {
  CHECK(pad_errors(edit(kPadKeymap, "\"motion.start\"", "\"motion.strat\"")) ==
        Errors{"k.toml:18:10: error: unknown action 'motion.strat' (did you mean "
               "'motion.start'?)"});
  CHECK(pad_errors(edit(kPadKeymap, "layer = \"both\"", "layer = \"all\"")) ==
        Errors{"k.toml:37:9: error: 'layer' in [[gamepad.button]] #5 is 'all'; expected one of "
               "'base', 'modifier', 'both'"});
  CHECK(pad_errors(edit(kPadKeymap, "control = \"steer\"", "control = \"turn\"")) ==
        Errors{"k.toml:41:11: error: 'control' in [[gamepad.axis]] #1 is 'turn'; expected one of "
               "'speed', 'steer', 'param'"});
  CHECK(pad_errors(edit(kPadKeymap, "control = \"steer\"\n", "")) ==
        Errors{"k.toml:39:1: error: missing key 'control' in [[gamepad.axis]] #1"});
  CHECK(pad_errors(edit(kPadKeymap, "invert = true", "invert = 1")) ==
        Errors{"k.toml:49:10: error: 'invert' in [[gamepad.axis]] #2 must be true or false, not "
               "an integer"});
}

TEST_CASE("No axis number is NaN, infinite or out of range", "[config][gamepad]") {
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"deadzone = 0.2", "deadzone = 0.95",
       "k.toml:46:12: error: 'deadzone' in [[gamepad.axis]] #2 is 0.95, outside [0, 0.9]"},
      {"deadzone = 0.2", "deadzone = -0.1",
       "k.toml:46:12: error: 'deadzone' in [[gamepad.axis]] #2 is -0.1, outside [0, 0.9]"},
      {"deadzone = 0.2", "deadzone = nan",
       "k.toml:46:12: error: 'deadzone' in [[gamepad.axis]] #2 is nan, outside [0, 0.9]"},
      {"scale = 2", "scale = inf",
       "k.toml:47:9: error: 'scale' in [[gamepad.axis]] #2 is inf, outside [0, 10]"},
      {"scale = 2", "scale = -inf",
       "k.toml:47:9: error: 'scale' in [[gamepad.axis]] #2 is -inf, outside [0, 10]"},
      {"scale = 2", "scale = 0",
       "k.toml:47:9: error: 'scale' in [[gamepad.axis]] #2 is 0: the axis would do nothing"},
      {"scale = 2", "scale = 11",
       "k.toml:47:9: error: 'scale' in [[gamepad.axis]] #2 is 11, outside [0, 10]"},
      {"expo = 0.5", "expo = 1.5",
       "k.toml:48:8: error: 'expo' in [[gamepad.axis]] #2 is 1.5, outside [0, 1]"},
      {"expo = 0.5", "expo = -nan",
       "k.toml:48:8: error: 'expo' in [[gamepad.axis]] #2 is nan, outside [0, 1]"},
      {"expo = 0.5", "expo = \"soft\"",
       "k.toml:48:8: error: 'expo' in [[gamepad.axis]] #2 must be a number, not a string"},
  };
  for (const Case& c : cases) {
    INFO(c.to);
    CHECK(pad_errors(edit(kPadKeymap, c.from, c.to)) == Errors{c.expected});
  }
}

TEST_CASE("Every problem of a [gamepad] part is reported at once, in file order",
          "[config][gamepad]") {
  std::string text = edit(kPadKeymap, "\"dpup\"", "\"dup\"");
  text = edit(text, "deadzone = 0.2", "deadzone = 2");
  text = edit(text, "\"motion.start\"", "\"motion.strat\"");
  const Errors errors = pad_errors(text);
  REQUIRE(errors.size() == 3);
  CHECK(errors[0].starts_with("k.toml:18:10: error: unknown action 'motion.strat'"));
  CHECK(errors[1].starts_with("k.toml:25:10: error: 'button' in [[gamepad.button]] #3 is 'dup'"));
  CHECK(errors[2].starts_with("k.toml:46:12: error: 'deadzone'"));
}

TEST_CASE("The default keymap's gamepad part is the common layout", "[config][gamepad]") {
  const GamepadMapping g = shipped("default").gamepad;
  REQUIRE(g.present);
  CHECK(g.deadman == pad_button(PadButton::LeftShoulder));
  CHECK(g.modifier == pad_button(PadButton::RightShoulder));
  std::map<std::string, std::string> table;
  for (const PadButtonBinding& b : g.buttons) {
    const char* layer = b.layer == PadLayer::Base   ? ""
                        : b.layer == PadLayer::Both ? " (both)"
                                                    : " (modifier)";
    table[std::string(pad_button_name(static_cast<PadButton>(b.input.index))) + layer] =
        b.action_text;
  }
  CHECK(table == std::map<std::string, std::string>{{"b (both)", "motion.estop"},
                                                    {"x", "motion.stop"},
                                                    {"a", "motion.start"},
                                                    {"y", "motion.arm"},
                                                    {"back", "motion.clear_fault"},
                                                    {"start (both)", "ui.input_tester"},
                                                    {"dpup", "ui.param_prev"},
                                                    {"dpdown", "ui.param_next"},
                                                    {"dpleft", "gait.prev"},
                                                    {"dpright", "gait.next"},
                                                    {"leftstick (both)", "steer.center"},
                                                    {"dpup (modifier)", "ui.param_increase"},
                                                    {"dpdown (modifier)", "ui.param_decrease"},
                                                    {"dpleft (modifier)", "gait.slower"},
                                                    {"dpright (modifier)", "gait.faster"},
                                                    {"x (modifier)", "gait.reverse"},
                                                    {"a (modifier)", "motion.home"},
                                                    {"y (modifier)", "sequence.next"},
                                                    {"back (modifier)", "sequence.back"},
                                                    {"rightstick", "sequence.pause"},
                                                    {"rightstick (modifier)", "sequence.abort"}});
  REQUIRE(g.axes.size() == 3);
  CHECK(g.axes[0].control == AxisControl::Steer);
  CHECK(g.axes[1].control == AxisControl::Speed);
  CHECK(g.axes[1].invert);  // SDL's y is positive downwards: up is faster
  CHECK(g.axes[2].control == AxisControl::Param);
  CHECK(g.axes[2].layer == PadLayer::Modifier);
}
