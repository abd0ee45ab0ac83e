// Teach-in without a terminal: the keyframe list (capture, order, delete, times checked), the
// sequence it makes, the pose a capture takes, and the teach-in keys with fake play/save hooks.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "key_fixtures.hpp"
#include "snake/tui/key_handler.hpp"
#include "snake/tui/teach_session.hpp"

using namespace snake;
using Catch::Matchers::Contains;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

RobotModel four_modules() {
  RobotModel r;
  for (int n = 0; n < 4; ++n) r.modules.push_back(ModuleSpec{10 + n, 0.0, 1, -90.0, 90.0});
  return r;
}

std::vector<double> pose(double base) {
  return {base, base + 1.0, base + 2.0, base + 3.0};
}

/// The first angle of each keyframe: which pose is where.
std::vector<double> firsts(const TeachSession& t) {
  std::vector<double> out;
  for (const TeachKeyframe& k : t.keyframes()) out.push_back(k.angles_deg[0]);
  return out;
}

/// A snapshot of the 4-module robot holding `desired` while its servos read `read`.
LoopSnapshot still(MotionState state, const std::vector<double>& desired,
                   const std::vector<double>& read) {
  LoopSnapshot s;
  s.state = state;
  s.torque_on = state == MotionState::Armed;
  s.desired_deg = desired;
  s.goal_deg = desired;
  s.torque_expected.assign(4, s.torque_on ? 1 : 0);
  for (const double a : read) {
    ServoFeedback f;
    f.position_deg = a;
    f.stale = false;
    f.ever_read = true;
    s.feedback.push_back(f);
  }
  return s;
}

}  // namespace

TEST_CASE("Teach-in captures after the selected keyframe, reorders and deletes", "[tui][teach]") {
  TeachSession t;
  CHECK(t.capture(pose(10)).empty());
  CHECK(t.capture(pose(20)).empty());
  CHECK(t.capture(pose(30)).empty());
  CHECK(firsts(t) == std::vector<double>{10, 20, 30});
  CHECK(t.selected() == 2);
  // A capture goes after the selected keyframe, and is selected.
  t.select(0);
  CHECK(t.capture(pose(15), "lift").empty());
  CHECK(firsts(t) == std::vector<double>{10, 15, 20, 30});
  CHECK(t.selected() == 1);
  CHECK(t.keyframes()[1].name == "lift");
  CHECK(t.keyframes()[1].move_s == TeachSession::kDefaultMoveS);
  // Moving carries the selection along; the ends refuse.
  CHECK(t.move_down());
  CHECK(firsts(t) == std::vector<double>{10, 20, 15, 30});
  CHECK(t.selected() == 2);
  t.select(0);
  CHECK_FALSE(t.move_up());
  t.select(99);
  CHECK(t.selected() == 3);
  CHECK_FALSE(t.move_down());
  CHECK(t.move_up());
  CHECK(firsts(t) == std::vector<double>{10, 20, 30, 15});
  // Deleting the last selects the new last; deleting everything leaves nothing to delete.
  t.select(3);
  CHECK(t.remove());
  CHECK(t.selected() == 2);
  t.select(0);
  CHECK(t.remove());
  CHECK(firsts(t) == std::vector<double>{20, 30});
  CHECK(t.selected() == 0);
  CHECK(t.remove());
  CHECK(t.remove());
  CHECK_FALSE(t.remove());
  CHECK(t.empty());
}

TEST_CASE("Teach-in refuses poses it cannot play and times out of range", "[tui][teach]") {
  TeachSession t;
  CHECK_FALSE(t.capture(std::vector<double>{}).empty());
  CHECK_THAT(t.capture(std::vector<double>{0, kNaN, 0, 0}), Contains("module 1"));
  CHECK_FALSE(t.capture(std::vector<double>{0, 0, kInf, 0}).empty());
  CHECK(t.empty());
  CHECK_FALSE(t.set_move_s(1.0).empty());  // nothing selected
  REQUIRE(t.capture(pose(0)).empty());
  CHECK_THAT(t.capture(std::vector<double>{0, 0, 0}), Contains("3 modules"));
  for (const double bad : {kNaN, kInf, -kInf, -1.0, 0.0, 0.1, 61.0}) {
    INFO(bad);
    CHECK_FALSE(t.set_move_s(bad).empty());
  }
  for (const double bad : {kNaN, kInf, -0.5, 60.5}) {
    INFO(bad);
    CHECK_FALSE(t.set_hold_s(bad).empty());
  }
  CHECK(t.keyframes()[0].move_s == TeachSession::kDefaultMoveS);
  CHECK(t.keyframes()[0].hold_s == 0.0);
  CHECK(t.set_move_s(0.2).empty());
  CHECK(t.set_hold_s(0.0).empty());
  CHECK(t.set_hold_s(60.0).empty());
  CHECK(t.keyframes()[0].move_s == 0.2);
  CHECK(t.keyframes()[0].hold_s == 60.0);
  for (std::size_t i = 1; i < TeachSession::kMaxKeyframes; ++i) REQUIRE(t.capture(pose(0)).empty());
  CHECK_THAT(t.capture(pose(0)), Contains("the most"));
}

TEST_CASE("Teach-in makes a one-shot sequence of one keyframe phase with constant angles",
          "[tui][teach]") {
  const RobotModel robot = four_modules();
  TeachSession t;
  REQUIRE(t.capture(pose(10), "start").empty());
  REQUIRE(t.capture(pose(-20)).empty());
  REQUIRE(t.set_move_s(3.5).empty());
  REQUIRE(t.set_hold_s(1.25).empty());
  const SequenceSpec spec = t.to_spec(robot, "wave_hello");
  CHECK(spec.name == "wave_hello");
  CHECK(spec.module_count == 4);
  CHECK_FALSE(spec.loop);
  CHECK(spec.transition_s == TeachSession::kTransitionS);
  CHECK(spec.params.empty());
  REQUIRE(spec.phases.size() == 1);
  const SequencePhase& p = spec.phases[0];
  CHECK_FALSE(p.is_gait());
  CHECK_FALSE(p.wait);
  REQUIRE(p.keyframes.size() == 2);
  CHECK(p.keyframes[0].name == "start");
  CHECK(p.keyframes[1].name.empty());
  CHECK(p.keyframes[1].move_s == 3.5);
  CHECK(p.keyframes[1].hold_s == 1.25);
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(p.keyframes[k].angles_deg.size() == 4);
    for (std::size_t m = 0; m < 4; ++m) {
      const Expression& e = p.keyframes[k].angles_deg[m];
      CHECK(e.is_constant());
      CHECK(e.evaluate({}) == t.keyframes()[k].angles_deg[m]);
    }
  }
}

TEST_CASE("Typed times and names are checked", "[tui][teach]") {
  CHECK(parse_seconds("1.5") == 1.5);
  CHECK(parse_seconds(" 2 ") == 2.0);
  CHECK(parse_seconds("-1") == -1.0);  // a number: the range check refuses it
  for (const char* bad : {"", " ", "nan", "inf", "-inf", "1.5s", "1,5", "1e999", "two"}) {
    INFO(bad);
    CHECK_FALSE(parse_seconds(bad).has_value());
  }
  CHECK(valid_sequence_name("stairs_2"));
  CHECK(valid_sequence_name("Scan-left"));
  for (const char* bad : {"", "2stairs", "_x", "a b", "a/b", "../x", "a.toml",
                          "x1234567890123456789012345678901234567890"}) {
    INFO(bad);
    CHECK_FALSE(valid_sequence_name(bad));
  }
}

TEST_CASE("A capture takes what a limp servo reads and what a holding one was told",
          "[tui][teach]") {
  const RobotModel robot = four_modules();
  std::string why, note;
  // Limp, shaped by hand: the readings.
  const LoopSnapshot limp = still(MotionState::Disarmed, pose(0), pose(40));
  CHECK(present_pose(robot, limp, why) == pose(40));
  // Holding after a jog: the commanded pose, not the sagging readings.
  LoopSnapshot held = still(MotionState::Armed, pose(5), pose(4.5));
  CHECK(present_pose(robot, held, why) == pose(5));
  // One servo limp (servo.torque) while the others hold: its reading.
  held.torque_expected[2] = 0;
  CHECK(present_pose(robot, held, why) == std::vector<double>{5, 6, 6.5, 8});
  // Beyond a joint's limit (bent by hand): clamped, and said.
  LoopSnapshot far = still(MotionState::Disarmed, pose(0), {0, 95, 0, -120});
  CHECK(present_pose(robot, far, why, &note) == std::vector<double>{0, 90, 0, -90});
  CHECK(note == "clamped to the joint limits: module 1, 3");
  // A limp servo not read: nothing.
  LoopSnapshot stale = limp;
  stale.feedback[3].stale = true;
  CHECK_FALSE(present_pose(robot, stale, why).has_value());
  CHECK_THAT(why, Contains("module 3 (id 13) is not read"));
  stale.feedback[3].stale = false;
  stale.feedback[3].implausible = true;
  CHECK_FALSE(present_pose(robot, stale, why).has_value());
  // A holding pose that is not finite, or a robot in motion: nothing.
  held.desired_deg[0] = kNaN;
  CHECK_FALSE(present_pose(robot, held, why).has_value());
  for (const MotionState moving : {MotionState::Running, MotionState::Stopping}) {
    LoopSnapshot s = still(MotionState::Armed, pose(0), pose(0));
    s.state = moving;
    CHECK_FALSE(present_pose(robot, s, why).has_value());
    CHECK_THAT(why, Contains("moving"));
  }
  LoopSnapshot blending = still(MotionState::Armed, pose(0), pose(0));
  blending.blending = true;
  CHECK_FALSE(present_pose(robot, blending, why).has_value());
}

namespace {

/// The key handler in teach-in with fake play and save hooks.
struct TeachRig {
  RobotModel robot = four_modules();
  ConsoleInfo info;
  Keymap keymap;
  UiState ui;
  LogBook log;
  LoopSnapshot snapshot = still(MotionState::Disarmed, pose(0), pose(30));
  std::vector<Command> sent;
  int estops = 0;
  std::vector<std::pair<SequenceSpec, double>> played;
  std::string play_answer;
  std::vector<std::pair<SequenceSpec, bool>> saved;
  std::vector<SequenceSaveResult> save_answers;
  std::optional<KeyHandler> keys;

  TeachRig() {
    keymap.bindings = {bind("space", "motion.estop"),
                       bind("x", "motion.stop"),
                       bind("a", "motion.arm"),
                       bind("s", "motion.start"),
                       bind("w", "motion.start", BindingMode::Hold),
                       bind("S", "gait.save"),
                       bind("T", "ui.teach"),
                       bind("enter", "sequence.next"),
                       bind("backspace", "sequence.back"),
                       bind("up", "ui.param_prev"),
                       bind("down", "ui.param_next"),
                       bind("]", "ui.servo_next"),
                       bind("}", "servo.jog_up"),
                       bind("q", "app.quit")};
    info.robot = &robot;
    GaitSpec g;
    g.name = "sidewinding";
    info.sources.push_back(gait_source(g, {}));
    ConsoleHooks hooks;
    hooks.play_sequence = [this](SequenceSpec spec, double speed) {
      played.emplace_back(std::move(spec), speed);
      return play_answer;
    };
    hooks.save_sequence = [this](const SequenceSpec& spec, bool overwrite) {
      saved.emplace_back(spec, overwrite);
      REQUIRE(!save_answers.empty());
      SequenceSaveResult r = save_answers.front();
      save_answers.erase(save_answers.begin());
      return r;
    };
    keys.emplace(KeyOutput{[this](const Command& c) { sent.push_back(c); }, [this] { ++estops; }},
                 info, keymap, ui, log, hooks);
  }
  void press(const std::string& chord, double t = 0.0) {
    keys->handle(KeyEvent{chord, KeyEventType::Press, 0}, snapshot, t);
  }
  void type(const std::string& text, double t = 0.0) {
    for (const char c : text) press(std::string(1, c), t);
  }
  /// Shapes the (limp) robot to `p` and captures it.
  void capture(const std::vector<double>& p) {
    for (std::size_t m = 0; m < p.size(); ++m) snapshot.feedback[m].position_deg = p[m];
    press("enter");
  }
};

SequenceSaveResult answer(SequenceSaveResult::Status status, std::string path = {}) {
  SequenceSaveResult r;
  r.status = status;
  r.path = std::move(path);
  return r;
}

}  // namespace

TEST_CASE("T opens teach-in, enter captures, the list keys order it, T leaves and keeps it",
          "[tui][teach]") {
  TeachRig rig;
  rig.press("T");
  REQUIRE(rig.ui.overlay == Overlay::Teach);
  rig.capture(pose(30));
  rig.capture(pose(40));
  rig.capture(pose(50));
  REQUIRE(rig.ui.teach.keyframes.size() == 3);
  CHECK(rig.ui.teach.cursor == 2);
  CHECK_THAT(rig.ui.notice, Contains("keyframe 3 captured"));
  // enter is sequence.next in the keymap: in teach-in it captures, and nothing goes to the loop.
  CHECK(rig.sent.empty());
  rig.press("up");
  rig.press("pgup");
  CHECK(rig.ui.teach.keyframes[0].angles_deg == pose(40));
  CHECK(rig.ui.teach.cursor == 0);
  rig.press("down");
  rig.press("delete");
  REQUIRE(rig.ui.teach.keyframes.size() == 2);
  CHECK(rig.ui.teach.keyframes[1].angles_deg == pose(50));
  // backspace (sequence.back in the keymap) deletes too.
  rig.press("backspace");
  CHECK(rig.ui.teach.keyframes.size() == 1);
  CHECK(rig.sent.empty());
  rig.press("T");
  CHECK(rig.ui.overlay == Overlay::None);
  rig.press("T");
  CHECK(rig.ui.overlay == Overlay::Teach);
  CHECK(rig.ui.teach.keyframes.size() == 1);
  rig.press("esc");
  CHECK(rig.ui.overlay == Overlay::None);
}

TEST_CASE("In teach-in the stop stops, arming and jogging act on the selected servo",
          "[tui][teach]") {
  TeachRig rig;
  rig.press("T");
  rig.press("space");
  CHECK(rig.estops == 1);
  rig.press("a");
  rig.press("]");
  rig.press("}");
  REQUIRE(rig.sent.size() == 2);
  CHECK(rig.sent[0].action == ActionId::MotionArm);
  CHECK(rig.sent[1].action == ActionId::ServoJogUp);
  CHECK(rig.sent[1].servo_id == 11);
  CHECK(rig.ui.overlay == Overlay::Teach);
  // Armed and holding: a capture takes the commanded pose; moving, it is refused and said.
  rig.snapshot = still(MotionState::Armed, pose(7), pose(6));
  rig.press("enter");
  REQUIRE(rig.ui.teach.keyframes.size() == 1);
  CHECK(rig.ui.teach.keyframes[0].angles_deg == pose(7));
  rig.snapshot.state = MotionState::Running;
  rig.press("enter");
  CHECK(rig.ui.teach.keyframes.size() == 1);
  CHECK_THAT(rig.ui.notice, Contains("not captured"));
}

TEST_CASE("Teach-in times are typed, checked finite and in range", "[tui][teach]") {
  TeachRig rig;
  rig.press("T");
  rig.capture(pose(0));
  rig.capture(pose(10));
  rig.press("tab");
  REQUIRE(rig.ui.prompt_active);
  CHECK(rig.ui.prompt_for == PromptFor::TeachMove);
  CHECK_THAT(rig.ui.prompt_label, Contains("keyframe 2 move s (now 2)"));
  rig.type("3.5");
  rig.press("enter");
  REQUIRE(rig.ui.prompt_active);  // on to the hold time
  CHECK(rig.ui.prompt_for == PromptFor::TeachHold);
  rig.type("0.5");
  rig.press("enter");
  CHECK_FALSE(rig.ui.prompt_active);
  CHECK(rig.ui.teach.keyframes[1].move_s == 3.5);
  CHECK(rig.ui.teach.keyframes[1].hold_s == 0.5);
  // Not a number, not finite, out of range: refused, said, nothing changed.
  for (const std::string bad : {"nan", "inf", "1e999", "abc", "0.01", "-2", "100"}) {
    INFO(bad);
    rig.press("tab");
    rig.type(bad);
    rig.press("enter");
    CHECK_FALSE(rig.ui.prompt_active);
    CHECK_THAT(rig.ui.notice, Contains("not set"));
    CHECK(rig.ui.teach.keyframes[1].move_s == 3.5);
  }
  // Empty keeps the move time; the hold prompt follows. The first keyframe has only a hold time.
  rig.press("tab");
  rig.press("enter");
  CHECK(rig.ui.prompt_for == PromptFor::TeachHold);
  rig.press("esc");
  CHECK(rig.ui.teach.keyframes[1].move_s == 3.5);
  rig.press("up");
  rig.press("tab");
  CHECK(rig.ui.prompt_for == PromptFor::TeachHold);
  CHECK_THAT(rig.ui.prompt_label, Contains("keyframe 1 hold s"));
  // The stop stops while typing too.
  rig.press("space");
  CHECK(rig.estops == 1);
}

TEST_CASE("Teach-in plays slowly through the hook, and says why when refused", "[tui][teach]") {
  TeachRig rig;
  rig.press("T");
  rig.press("s");
  CHECK(rig.played.empty());  // nothing taught yet
  CHECK_THAT(rig.ui.notice, Contains("nothing to play"));
  rig.capture(pose(0));
  rig.capture(pose(20));
  rig.press("s");
  REQUIRE(rig.played.size() == 1);
  CHECK(rig.played[0].second == TeachSession::kPlaySpeed);
  CHECK(rig.played[0].first.phases.at(0).keyframes.size() == 2);
  CHECK(rig.sent.empty());  // not a motion.start: the hook starts it
  CHECK_THAT(rig.ui.notice, Contains("x stops"));
  // A held start would run without its deadman: refused.
  rig.press("w");
  CHECK(rig.played.size() == 1);
  CHECK_THAT(rig.ui.notice, Contains("latched start (s)"));
  rig.play_answer = "arm first";
  rig.press("s");
  CHECK(rig.played.size() == 2);
  CHECK_THAT(rig.ui.notice, Contains("not played: arm first"));
}

TEST_CASE("Teach-in saves under a typed name and overwrites only on a second press",
          "[tui][teach]") {
  TeachRig rig;
  rig.press("T");
  rig.press("S");
  CHECK_FALSE(rig.ui.prompt_active);  // nothing to save
  rig.capture(pose(0));
  rig.capture(pose(20));
  rig.press("S");
  REQUIRE(rig.ui.prompt_active);
  CHECK(rig.ui.prompt_for == PromptFor::TeachName);
  rig.type("wave");
  rig.save_answers = {answer(SequenceSaveResult::Status::Exists, "/g/wave.toml"),
                      answer(SequenceSaveResult::Status::Saved, "/g/wave.toml")};
  rig.press("enter", 1.0);
  REQUIRE(rig.saved.size() == 1);
  CHECK(rig.saved[0].first.name == "wave");
  CHECK_FALSE(rig.saved[0].second);
  CHECK_THAT(rig.ui.notice, Contains("wave.toml exists: press S again within 1 s to overwrite"));
  // The second press within a second overwrites what was asked about, without asking the name.
  rig.press("S", 1.5);
  REQUIRE(rig.saved.size() == 2);
  CHECK(rig.saved[1].second);
  CHECK(rig.saved[1].first.phases.at(0).keyframes.size() == 2);
  CHECK_FALSE(rig.ui.prompt_active);
  CHECK(rig.ui.teach.saved_as == "wave");
  CHECK_THAT(rig.ui.notice, Contains("saved wave.toml"));
  REQUIRE(rig.log.size() == 1);
  CHECK_THAT(rig.log.at(0).text, Contains("/g/wave.toml"));
  // Too late, the question is gone: the next S asks the name again (offering the last one).
  rig.save_answers = {answer(SequenceSaveResult::Status::Exists)};
  rig.press("S", 3.0);
  rig.press("enter", 3.0);
  rig.press("S", 5.0);
  CHECK(rig.saved.size() == 3);
  CHECK(rig.ui.prompt_active);
  CHECK(rig.ui.prompt_text == "wave");
  rig.press("esc");
  // A bad name, or a gait's name, is refused before the hook.
  for (const std::string bad : {"2x", "sidewinding"}) {
    rig.press("S", 10.0);
    rig.ui.prompt_text.clear();
    rig.type(bad);
    rig.press("enter", 10.0);
    CHECK(rig.saved.size() == 3);
    CHECK_THAT(rig.ui.notice, Contains("not saved"));
  }
}
