// Playing a recorded run on the robot asks first (issue 14): motion.start on a source of kind
// "replay" shows a question and only a second press within KeyHandler::kPlayConfirmS starts it.
// Time is passed in: nothing waits.

#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "key_fixtures.hpp"
#include "snake/tui/key_handler.hpp"

using namespace snake;
using Catch::Matchers::Contains;

namespace {

struct Rig {
  RobotModel robot;
  ConsoleInfo info;
  Keymap keymap;
  UiState ui;
  LogBook log;
  LoopSnapshot snapshot;
  std::vector<Command> sent;
  int estops = 0;
  std::optional<KeyHandler> keys;

  Rig() {
    for (int n = 0; n < 4; ++n) robot.modules.push_back(ModuleSpec{10 + n, 0.0, 1, -90.0, 90.0});
    keymap.bindings = {bind("space", "motion.estop"),
                       bind("s", "motion.start"),
                       bind("w", "motion.start", BindingMode::Hold),
                       bind("a", "motion.arm"),
                       bind("]", "ui.servo_next"),
                       bind("g", "ui.gait_picker")};
    info.robot = &robot;
    GaitSpec gait;
    gait.name = "sidewinding";
    info.sources.push_back(gait_source(gait, {}));
    SourceInfo replay;
    replay.name = "replay:run.csv";
    replay.kind = "replay";
    info.sources.push_back(replay);
    snapshot.state = MotionState::Armed;
    snapshot.torque_on = true;
    snapshot.gait = 1;  // the replay is selected
    keys.emplace(KeyOutput{[this](const Command& c) { sent.push_back(c); }, [this] { ++estops; }},
                 info, keymap, ui, log);
  }
  void press(const std::string& chord, double t, KeyEventType type = KeyEventType::Press) {
    keys->handle(KeyEvent{chord, type, 0}, snapshot, t);
  }
  int starts() const {
    int n = 0;
    for (const Command& c : sent) n += c.action == ActionId::MotionStart;
    return n;
  }
};

}  // namespace

TEST_CASE("motion.start on a recorded run asks, and a second press within 2 s starts it",
          "[tui][replay]") {
  Rig rig;
  rig.press("s", 10.0);
  CHECK(rig.starts() == 0);
  CHECK(rig.ui.notice == "play the recorded run on the robot? press s again within 2 s");
  rig.press("s", 11.9);
  CHECK(rig.starts() == 1);
  CHECK(rig.ui.notice.empty());
  CHECK(KeyHandler::kPlayConfirmS == 2.0);
}

TEST_CASE("A second press too late, or after another key, only asks again", "[tui][replay]") {
  Rig rig;
  rig.press("s", 10.0);
  rig.press("s", 12.1);  // the window has passed: this press asks anew
  CHECK(rig.starts() == 0);
  CHECK_THAT(rig.ui.notice, Contains("play the recorded run on the robot?"));
  rig.press("s", 13.0);  // within the new question's window
  CHECK(rig.starts() == 1);

  rig.sent.clear();
  rig.press("s", 20.0);
  rig.press("]", 20.3);  // any other key closes the question
  CHECK(rig.ui.notice.empty());
  rig.press("s", 20.6);
  CHECK(rig.starts() == 0);
  CHECK_THAT(rig.ui.notice, Contains("play the recorded run"));
  // The stop key stops and closes the question too.
  rig.press("space", 20.8);
  CHECK(rig.estops == 1);
  CHECK(rig.ui.notice.empty());
  rig.press("s", 21.0);
  CHECK(rig.starts() == 0);
  // The question runs out of the status line by itself.
  rig.keys->tick(rig.snapshot, 23.5);
  CHECK(rig.ui.notice.empty());
}

TEST_CASE("A held start key's auto-repeat does not answer its own question", "[tui][replay]") {
  Rig rig;
  rig.press("w", 5.0);
  for (int i = 1; i <= 10; ++i) rig.press("w", 5.0 + 0.03 * i, KeyEventType::Repeat);
  CHECK(rig.starts() == 0);
  CHECK_THAT(rig.ui.notice, Contains("press w again within 2 s"));
  rig.press("w", 6.0);  // a new press: confirmed, the held start (with its lease) goes out
  REQUIRE(rig.starts() == 1);
  CHECK(rig.sent.back().held);
  // Running: the repeats renew the lease, unasked.
  rig.snapshot.state = MotionState::Running;
  rig.press("w", 6.05, KeyEventType::Repeat);
  CHECK(rig.starts() == 2);
}

TEST_CASE("Only a start that would play a recorded run asks", "[tui][replay]") {
  Rig rig;
  // A gait starts at once.
  rig.snapshot.gait = 0;
  rig.press("s", 1.0);
  CHECK(rig.starts() == 1);
  // Disarmed: the loop refuses ("arm first") and says so; no question first.
  rig.snapshot.gait = 1;
  rig.snapshot.state = MotionState::Disarmed;
  rig.press("s", 2.0);
  CHECK(rig.starts() == 2);
  CHECK(rig.ui.notice.empty());
  // Latched: the loop refuses too.
  rig.snapshot.state = MotionState::EStop;
  rig.press("s", 3.0);
  CHECK(rig.starts() == 3);
  // Stopping: a start resumes the run on the robot, so it asks.
  rig.snapshot.state = MotionState::Stopping;
  rig.press("s", 4.0);
  CHECK(rig.starts() == 3);
  CHECK_THAT(rig.ui.notice, Contains("play the recorded run"));
  rig.press("s", 4.5);
  CHECK(rig.starts() == 4);
  // Armed again, the next start asks again: each play is confirmed.
  rig.snapshot.state = MotionState::Armed;
  rig.press("s", 5.0);
  CHECK(rig.starts() == 4);
}
