// The console's key handling without a terminal: the overlays let the stop and `c` through, the
// picker only selects, the two-press guards, the servo cursor, the log view, typed marks,
// gait.save and key release. Time is passed in: nothing waits.

#include "snake/tui/key_handler.hpp"
#include "key_fixtures.hpp"

#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

using namespace snake;

namespace {

/// The shipped default keymap's bindings that these tests use.
Keymap default_like() {
  Keymap k;
  k.name = "test";
  k.bindings = {bind("space", "motion.estop"),
                bind("x", "motion.stop"),
                bind("a", "motion.arm"),
                bind("A", "motion.disarm"),
                bind("c", "motion.clear_fault"),
                bind("h", "motion.home"),
                bind("s", "motion.start"),
                bind("w", "motion.start", BindingMode::Hold),
                bind("g", "ui.gait_picker"),
                bind("up", "ui.param_prev"),
                bind("down", "ui.param_next"),
                bind("+", "ui.param_increase"),
                bind("[", "ui.servo_prev"),
                bind("]", "ui.servo_next"),
                bind("i", "ui.servo_detail"),
                bind("b", "servo.reboot"),
                bind("}", "servo.jog_up"),
                bind("{", "servo.jog_down"),
                bind("enter", "sequence.next"),
                bind("backspace", "sequence.back"),
                bind("f", "sequence.pause"),
                bind("X", "sequence.abort", BindingMode::Toggle, {"hold"}),
                bind("t", "servo.torque"),
                bind("m", "ui.mark"),
                bind("M", "record.mark", BindingMode::Toggle, {"mark"}),
                bind("L", "ui.log"),
                bind("S", "gait.save"),
                bind("pgup", "ui.scroll_up"),
                bind("?", "ui.help"),
                bind("q", "app.quit")};
  return k;
}

struct Rig {
  RobotModel robot;
  std::vector<GaitSpec> gaits;
  ConsoleInfo info;
  Keymap keymap = default_like();
  UiState ui;
  LogBook log;
  LoopSnapshot snapshot;
  std::vector<Command> sent;
  int estops = 0;
  std::vector<std::pair<std::vector<double>, bool>> save_calls;
  std::vector<GaitSaveResult> save_results;  ///< what the save hook answers, in turn
  std::optional<KeyHandler> keys;

  explicit Rig(bool with_save_hook = true) {
    for (int n = 0; n < 4; ++n) robot.modules.push_back(ModuleSpec{10 + n, 0.0, 1, -90.0, 90.0});
    gaits.resize(3);
    gaits[0].name = "sidewinding";
    gaits[1].name = "slithering";
    gaits[2].name = "rolling";
    info.robot = &robot;
    for (const GaitSpec& g : gaits) {
      info.sources.push_back(gait_source(g, {"lateral.amplitude_deg", "lateral.offset_deg"}));
    }
    snapshot.state = MotionState::Armed;
    snapshot.torque_on = true;
    snapshot.param_value = {35.0, 2.0, 0.0};
    snapshot.param_count = 2;
    ConsoleHooks hooks;
    if (with_save_hook) {
      hooks.save_gait = [this](std::size_t gait, std::span<const double> values, bool overwrite) {
        REQUIRE(gait == snapshot.gait);
        save_calls.emplace_back(std::vector<double>(values.begin(), values.end()), overwrite);
        REQUIRE(!save_results.empty());
        GaitSaveResult r = save_results.front();
        save_results.erase(save_results.begin());
        return r;
      };
    }
    keys.emplace(KeyOutput{[this](const Command& c) { sent.push_back(c); }, [this] { ++estops; }},
                 info, keymap, ui, log, hooks);
  }

  void press(const std::string& chord, double t = 0.0, KeyEventType type = KeyEventType::Press,
             std::uint32_t key = 0) {
    keys->handle(KeyEvent{chord, type, key}, snapshot, t);
  }
  void type(const std::string& text, double t = 0.0) {
    for (const char c : text) press(c == ' ' ? "space" : std::string(1, c), t);
  }
  /// The actions sent, in order.
  std::vector<ActionId> actions() const {
    std::vector<ActionId> out;
    for (const Command& c : sent) out.push_back(c.action);
    return out;
  }
};

using Actions = std::vector<ActionId>;

}  // namespace

TEST_CASE("help closes on any key and lets the stop, clear and quit through", "[tui]") {
  Rig rig;
  rig.press("?");
  CHECK(rig.ui.overlay == Overlay::Help);
  rig.press("c");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.actions() == Actions{ActionId::MotionClearFault});
  // The stop acts in the help and leaves it open (nothing else changed).
  rig.press("?");
  rig.press("space");
  CHECK(rig.estops == 1);
  // A key that would move the robot only closes the help.
  rig.press("s");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.actions() == Actions{ActionId::MotionClearFault});
  // The help key closes it without opening it again; a view key opens its view.
  rig.press("?");
  rig.press("?");
  CHECK(rig.ui.overlay == Overlay::None);
  rig.press("?");
  rig.press("L");
  CHECK(rig.ui.overlay == Overlay::Log);
}

TEST_CASE("the gait picker only selects: start picks and does not start", "[tui]") {
  Rig rig;
  rig.press("g");
  CHECK(rig.ui.overlay == Overlay::GaitPicker);
  CHECK(rig.ui.picker_cursor == 0);
  rig.press("down");
  rig.press("s");
  CHECK(rig.ui.overlay == Overlay::None);
  REQUIRE(rig.sent.size() == 1);
  CHECK(rig.sent[0].action == ActionId::GaitSelect);
  CHECK(rig.sent[0].text_view() == "slithering");
  // Enter picks too; esc closes without picking; c and the stop act in the picker.
  rig.press("g");
  rig.press("up");
  rig.press("enter");
  CHECK(rig.sent.back().text_view() == "rolling");
  rig.press("g");
  rig.press("c");
  rig.press("space");
  CHECK(rig.ui.overlay == Overlay::GaitPicker);
  rig.press("esc");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.actions() ==
        Actions{ActionId::GaitSelect, ActionId::GaitSelect, ActionId::MotionClearFault});
  CHECK(rig.estops == 1);
}

TEST_CASE("disarm and home while a gait runs need a second press within 1 s", "[tui]") {
  Rig rig;
  rig.snapshot.state = MotionState::Running;
  rig.press("A", 10.0);
  CHECK(rig.sent.empty());
  CHECK(rig.ui.notice == "gait running: press A again within 1 s to disarm");
  rig.press("A", 10.6);
  CHECK(rig.actions() == Actions{ActionId::MotionDisarm});
  CHECK(rig.ui.notice.empty());
  // A single press, then too long: the question runs out and the next press asks again.
  rig.sent.clear();
  rig.press("h", 20.0);
  CHECK(rig.ui.notice == "gait running: press h again within 1 s to home");
  CHECK(rig.keys->tick(rig.snapshot, 20.5) == false);
  CHECK(rig.keys->tick(rig.snapshot, 21.1) == true);
  CHECK(rig.ui.notice.empty());
  rig.press("h", 21.5);
  CHECK(rig.sent.empty());
  // Another key between the two presses cancels the question.
  rig.press("+", 21.6);
  rig.press("h", 21.7);
  CHECK(rig.actions() == Actions{ActionId::GaitIncrease});
  // An auto-repeat is not a second press (the kitty protocol tells them apart).
  rig.sent.clear();
  rig.press("A", 30.0);
  rig.press("A", 30.3, KeyEventType::Repeat);
  CHECK(rig.sent.empty());
  // While stopping too; with nothing moving, at once.
  rig.snapshot.state = MotionState::Stopping;
  rig.press("A", 40.0);
  CHECK(rig.sent.empty());
  rig.snapshot.state = MotionState::Armed;
  rig.press("A", 50.0);
  CHECK(rig.actions() == Actions{ActionId::MotionDisarm});
}

TEST_CASE("quit while armed asks the same, disarmed it quits at once", "[tui]") {
  Rig rig;
  rig.press("q", 1.0);
  CHECK(rig.sent.empty());
  CHECK(rig.ui.notice == "armed: press q again within 1 s to quit");
  rig.press("q", 1.9);
  CHECK(rig.actions() == Actions{ActionId::AppQuit});
  rig.sent.clear();
  rig.snapshot.torque_on = false;
  rig.snapshot.state = MotionState::Disarmed;
  rig.press("q", 5.0);
  CHECK(rig.actions() == Actions{ActionId::AppQuit});
  // The stop closes an open question.
  rig.sent.clear();
  rig.snapshot.torque_on = true;
  rig.press("q", 6.0);
  rig.press("space", 6.1);
  CHECK(rig.ui.notice.empty());
  rig.press("q", 6.2);
  CHECK(rig.sent.empty());
}

TEST_CASE("servo actions without an id act on the servo under the cursor", "[tui]") {
  Rig rig;
  rig.press("b");
  rig.press("]");
  rig.press("]");
  rig.press("t");
  for (int k = 0; k < 5; ++k) rig.press("]");  // clamped at the last module
  rig.press("b");
  for (int k = 0; k < 6; ++k) rig.press("[");  // and at the first
  rig.press("b");
  REQUIRE(rig.sent.size() == 4);
  CHECK(rig.sent[0].action == ActionId::ServoReboot);
  CHECK(rig.sent[0].servo_id == 10);
  CHECK(rig.sent[1].action == ActionId::ServoTorque);
  CHECK(rig.sent[1].servo_id == 12);
  CHECK(rig.sent[2].servo_id == 13);
  CHECK(rig.sent[3].servo_id == 10);
  CHECK(rig.ui.servo_cursor == 0);
  // A keymap that names the id keeps it.
  rig.keymap.bindings.push_back(bind("B", "servo.reboot", BindingMode::Toggle, {"7"}));
  rig.press("B");
  CHECK(rig.sent.back().servo_id == 7);
}

TEST_CASE("the detail view reads the selected servo at once, on cursor moves and every second",
          "[tui]") {
  Rig rig;
  rig.press("]", 0.0);
  rig.press("i", 1.0);
  CHECK(rig.ui.overlay == Overlay::ServoDetail);
  REQUIRE(rig.sent.size() == 1);
  CHECK(rig.sent[0].action == ActionId::ServoInspect);
  CHECK(rig.sent[0].servo_id == 11);
  rig.keys->tick(rig.snapshot, 1.5);
  CHECK(rig.sent.size() == 1);
  rig.keys->tick(rig.snapshot, 2.0);
  CHECK(rig.sent.size() == 2);
  rig.press("]", 2.2);
  REQUIRE(rig.sent.size() == 3);
  CHECK(rig.sent[2].servo_id == 12);
  // The servo keys act on the servo shown; c and the stop act; i closes, and the reads stop.
  rig.press("b", 2.3);
  CHECK(rig.sent.back().action == ActionId::ServoReboot);
  CHECK(rig.sent.back().servo_id == 12);
  rig.press("c", 2.4);
  CHECK(rig.sent.back().action == ActionId::MotionClearFault);
  rig.press("i", 2.5);
  CHECK(rig.ui.overlay == Overlay::None);
  const std::size_t sent = rig.sent.size();
  rig.keys->tick(rig.snapshot, 10.0);
  CHECK(rig.sent.size() == sent);
}

TEST_CASE("the log view scrolls, filters, acknowledges the findings and closes", "[tui]") {
  Rig rig;
  for (int k = 0; k < 100; ++k) {
    ControlEvent e;
    e.set_text("line " + std::to_string(k));
    rig.log.add(e);
  }
  rig.keys->set_screen_rows(24);
  CHECK_FALSE(rig.ui.findings_acknowledged);
  rig.press("L");
  CHECK(rig.ui.overlay == Overlay::Log);
  CHECK(rig.ui.findings_acknowledged);
  CHECK(rig.ui.log_scroll == 0);
  rig.press("up");
  rig.press("up", 0.0, KeyEventType::Repeat);
  CHECK(rig.ui.log_scroll == 2);
  rig.press("pgup");
  CHECK(rig.ui.log_scroll == 22);
  rig.press("down");
  CHECK(rig.ui.log_scroll == 21);
  for (int k = 0; k < 10; ++k) rig.press("pgup");
  CHECK(rig.ui.log_scroll == 99);  // no further than the oldest line
  rig.press("pgdn");
  CHECK(rig.ui.log_scroll == 79);
  rig.press("f");
  CHECK(rig.ui.log_filter == LogFilter::Faults);
  CHECK(rig.ui.log_scroll == 0);
  for (int k = 0; k < 4; ++k) rig.press("f");
  CHECK(rig.ui.log_filter == LogFilter::All);
  // Keys that would move the robot do nothing here; c and the stop act.
  rig.press("s");
  rig.press("c");
  rig.press("space");
  CHECK(rig.actions() == Actions{ActionId::MotionClearFault});
  CHECK(rig.estops == 1);
  rig.press("esc");
  CHECK(rig.ui.overlay == Overlay::None);
  rig.press("L");
  rig.press("L");
  CHECK(rig.ui.overlay == Overlay::None);
}

TEST_CASE("m types a mark: enter drops it, esc cancels, the stop still stops", "[tui]") {
  Rig rig;
  rig.press("m");
  CHECK(rig.ui.prompt_active);
  // Space is the stop: it cannot be typed, and the label says so.
  CHECK(rig.ui.prompt_label == "mark (space = STOP): ");
  rig.type("slip hqre");
  CHECK(rig.estops == 1);
  CHECK(rig.ui.prompt_text == "sliphqre");  // c and q are letters here, not clear and quit
  rig.press("backspace");
  rig.press("backspace");
  rig.press("backspace");
  rig.press("backspace");
  rig.type("-here");
  CHECK(rig.ui.prompt_text == "slip-here");
  CHECK(rig.sent.empty());
  rig.press("enter");
  CHECK_FALSE(rig.ui.prompt_active);
  REQUIRE(rig.sent.size() == 1);
  CHECK(rig.sent[0].action == ActionId::RecordMark);
  CHECK(rig.sent[0].text_view() == "slip-here");
  // Empty: nothing. Esc: nothing.
  rig.press("m");
  rig.press("enter");
  rig.press("m");
  rig.type("oops");
  rig.press("esc");
  CHECK_FALSE(rig.ui.prompt_active);
  CHECK(rig.sent.size() == 1);
  // A text as long as a command holds, and no longer.
  rig.press("m");
  rig.type(std::string(200, 'z'));
  CHECK(rig.ui.prompt_text.size() == Command::kTextCapacity - 1);
  // A keymap whose stop is not printable: every character can be typed.
  rig.keymap.bindings[0].chord = "f1";
  rig.press("esc");
  rig.press("m");
  CHECK(rig.ui.prompt_label == "mark: ");
}

TEST_CASE("gait.save saves the values in effect and asks before overwriting", "[tui]") {
  Rig rig;
  GaitSaveResult exists;
  exists.status = GaitSaveResult::Status::Exists;
  exists.path = "/tmp/gaits/sidewinding-tuned.toml";
  GaitSaveResult saved;
  saved.status = GaitSaveResult::Status::Saved;
  saved.path = "/tmp/gaits/sidewinding-tuned.toml";
  saved.changes = {"lateral.amplitude_deg 29 -> 35", "lateral.offset_deg 0 -> 2"};
  rig.save_results = {exists, saved};
  rig.press("S", 1.0);
  REQUIRE(rig.save_calls.size() == 1);
  CHECK(rig.save_calls[0].first == std::vector<double>{35.0, 2.0});  // param_count of them
  CHECK_FALSE(rig.save_calls[0].second);
  CHECK(rig.ui.notice == "sidewinding-tuned.toml exists: press S again within 1 s to overwrite");
  rig.press("S", 1.5);
  REQUIRE(rig.save_calls.size() == 2);
  CHECK(rig.save_calls[1].second);
  // The recording gets a short mark, the log the whole list.
  REQUIRE(rig.sent.size() == 1);
  CHECK(rig.sent[0].action == ActionId::RecordMark);
  CHECK(rig.sent[0].text_view() ==
        "saved tuned gait to /tmp/gaits/sidewinding-tuned.toml: lateral.amplitude_deg 29 -> 35, "
        "later...");
  REQUIRE(rig.log.size() == 1);
  CHECK(rig.log.at(0).text ==
        "gait.save: saved tuned gait to /tmp/gaits/sidewinding-tuned.toml: "
        "lateral.amplitude_deg 29 -> 35, lateral.offset_deg 0 -> 2");
  // Exists, then too late: no overwrite.
  rig.save_results = {exists, exists};
  rig.press("S", 10.0);
  rig.press("S", 11.5);
  CHECK(rig.save_calls.size() == 4);
  CHECK_FALSE(rig.save_calls[3].second);
  // A failure is in the log and the recording.
  GaitSaveResult failed;
  failed.message = "cannot write /ro/sidewinding-tuned.toml: read-only file system";
  rig.save_results = {failed};
  rig.press("S", 20.0);
  CHECK(rig.sent.back().text_view() ==
        "gait.save failed: cannot write /ro/sidewinding-tuned.toml: read-only file system");
  CHECK(rig.log.at(rig.log.size() - 1).kind == EventKind::Warning);
}

TEST_CASE("gait.save without a save hook says so", "[tui]") {
  Rig rig(false);
  rig.press("S", 1.0);
  CHECK(rig.ui.notice == "saving is not available");
  CHECK(rig.sent.empty());
}

TEST_CASE("a released hold key ends its lease at once, other releases do nothing", "[tui]") {
  Rig rig;
  rig.press("w", 0.0, KeyEventType::Press, 119);
  rig.press("w", 0.5, KeyEventType::Repeat, 119);
  rig.press("w", 0.6, KeyEventType::Release, 119);
  REQUIRE(rig.sent.size() == 3);
  for (const Command& c : rig.sent) {
    CHECK(c.action == ActionId::MotionStart);
    CHECK(c.held);
  }
  CHECK_FALSE(rig.sent[0].released);
  CHECK_FALSE(rig.sent[1].released);
  CHECK(rig.sent[2].released);
  // A toggle key's release and repeat do nothing (a held `s` starts once).
  rig.press("s", 1.0, KeyEventType::Press, 115);
  rig.press("s", 1.5, KeyEventType::Repeat, 115);
  rig.press("s", 1.6, KeyEventType::Release, 115);
  CHECK(rig.sent.size() == 4);
  // A release pairs with its press by the physical key, whatever the chord says by then.
  rig.keymap.bindings.push_back(bind("W", "motion.start", BindingMode::Hold));
  rig.press("W", 2.0, KeyEventType::Press, 119);
  rig.press("w", 2.5, KeyEventType::Release, 119);
  REQUIRE(rig.sent.size() == 6);
  CHECK(rig.sent[5].released);
  // A release with no press (the press came before the console started) does nothing.
  rig.press("w", 3.0, KeyEventType::Release, 119);
  CHECK(rig.sent.size() == 6);
}

TEST_CASE("The jog keys turn the joint under the servo cursor, and repeat while held", "[tui]") {
  Rig rig;
  rig.press("]");
  rig.press("]");
  rig.press("}");
  rig.press("}", 0.1, KeyEventType::Repeat);
  rig.press("{");
  REQUIRE(rig.actions() ==
          Actions{ActionId::ServoJogUp, ActionId::ServoJogUp, ActionId::ServoJogDown});
  for (const Command& c : rig.sent) CHECK(c.servo_id == 12);  // module 2
}

TEST_CASE("The gate keys go to the loop as they are, the help only closes on them", "[tui]") {
  Rig rig;
  rig.press("enter");
  rig.press("backspace");
  rig.press("f");
  rig.press("X");
  REQUIRE(rig.actions() == Actions{ActionId::SequenceNext, ActionId::SequenceBack,
                                   ActionId::SequencePause, ActionId::SequenceAbort});
  CHECK(rig.sent[3].text_view() == "hold");
  // A key pressed to dismiss the help must not set the sequence going.
  rig.press("?");
  rig.press("enter");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.sent.size() == 4);
}

TEST_CASE("A parameter cursor past the selected source's parameters adjusts the last one shown",
          "[tui]") {
  // The view clamps the cursor to the last row (a gait with many parameters, then one with few,
  // such as a sequence with one): + must adjust the row the cursor is drawn on, not nothing.
  Rig rig;
  rig.ui.param_cursor = 9;
  rig.press("+");
  REQUIRE(rig.sent.size() == 1);
  CHECK(rig.sent[0].action == ActionId::GaitIncrease);
  CHECK(rig.sent[0].text_view() == "lateral.offset_deg");
}

TEST_CASE("ui.world toggles the world view in the shape's pane and opens no overlay", "[tui]") {
  Rig rig;
  rig.keymap.bindings.push_back(bind("W", "ui.world"));  // as the shipped keymaps bind it
  CHECK_FALSE(rig.ui.world_view);
  rig.press("W");
  CHECK(rig.ui.world_view);
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK(rig.sent.empty());  // the console's own: nothing for the robot
  rig.press("W");
  CHECK_FALSE(rig.ui.world_view);
  // An auto-repeat of a held W is not a second press: it would flicker the pane.
  rig.press("W");
  rig.press("W", 0.1, KeyEventType::Repeat);
  CHECK(rig.ui.world_view);
  // From the help it closes the help and switches the pane, like the other view keys; an open
  // detail view stays open.
  rig.press("?");
  rig.press("W");
  CHECK(rig.ui.overlay == Overlay::None);
  CHECK_FALSE(rig.ui.world_view);
  rig.press("i");
  REQUIRE(rig.ui.overlay == Overlay::ServoDetail);
  rig.press("W");
  CHECK(rig.ui.world_view);
  CHECK(rig.ui.overlay == Overlay::ServoDetail);
}
