// The teach-in screen: what the robot does and what a capture takes, the keyframes with their
// times and angles, the keys; at 80 x 24, larger, and in ASCII.

#include <catch2/catch.hpp>

#include <string>

#include "snake/view/console_view.hpp"
#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

UiState teaching(std::size_t keyframes) {
  UiState ui;
  ui.overlay = Overlay::Teach;
  for (std::size_t k = 0; k < keyframes; ++k) {
    TeachKeyframe f;
    f.name = k == 0 ? "flat" : k == 1 ? "lift head" : "";
    for (std::size_t m = 0; m < 16; ++m) {
      f.angles_deg.push_back(static_cast<double>(k) * 10.0 - static_cast<double>(m) * 3.3);
    }
    f.move_s = 2.0 + static_cast<double>(k);
    f.hold_s = k == 1 ? 0.5 : 0.0;
    ui.teach.keyframes.push_back(f);
  }
  ui.teach.cursor = keyframes > 1 ? 1 : 0;
  ui.servo_cursor = 4;
  return ui;
}

TextCanvas screen(const ViewRig& rig, const LoopSnapshot& s, const UiState& ui, int w, int h) {
  const ServoHistory history(16);
  TextCanvas c = render_console(rig.info, s, history, LogBook{}, ui, w, h);
  check_fits(c);
  return c;
}

}  // namespace

TEST_CASE("the teach-in screen lists the keyframes, what the robot does and the keys",
          "[view][teach]") {
  ViewRig rig;
  rig.info.keys.push_back({"T", "ui.teach", "teach-in", false});
  rig.info.keys.push_back({"{", "servo.jog_down", "jog down", false});
  rig.info.keys.push_back({"}", "servo.jog_up", "jog up", false});
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.state = MotionState::Armed;
  s.torque_on = true;
  const UiState ui = teaching(3);
  const TextCanvas c = screen(rig, s, ui, 80, 24);
  check_golden("teach_80x24", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("teach-in: 3 keyframes"));
  CHECK_THAT(text, Contains("ARMED, holding: k/j pick a joint, {/} jog it"));
  CHECK_THAT(text, Contains("now: module 4"));
  CHECK_THAT(text, Contains("start"));  // the first keyframe's move time is not used
  CHECK_THAT(text, Contains("lift head"));
  CHECK_THAT(text, Contains("enter capture"));
  CHECK_THAT(text, Contains("s play x0.5"));
  CHECK_THAT(text, Contains("S save"));
  const TextCanvas big = screen(rig, s, ui, 120, 40);
  check_golden("teach_120x40", big.to_text());
  // Every angle of a keyframe at 120 columns.
  CHECK_THAT(big.to_text(), Contains("10 7 3 0 -3 -7 -10 -13 -16 -20 -23 -26 -30 -33 -36 -40"));

  // Limp and shaped by hand; one servo not read: the screen says a capture is not possible.
  s.state = MotionState::Disarmed;
  s.torque_on = false;
  s.feedback[3].stale = true;
  const TextCanvas limp = screen(rig, s, teaching(0), 80, 24);
  CHECK_THAT(limp.to_text(), Contains("DISARMED, limp: shape it by hand, enter captures it"));
  CHECK_THAT(limp.to_text(), Contains("now: module 3 (id 4) is not read"));
  CHECK_THAT(limp.to_text(), Contains("nothing yet"));

  rig.info.ascii = true;
  s.feedback[3].stale = false;
  const TextCanvas a = screen(rig, s, teaching(30), 80, 24);
  check_golden("teach_ascii_80x24", a.to_text());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) CHECK(a.at(x, y).ch < 0x80);
  }
}
