// A keyframe sequence on screen: the phase, keyframe or gait phase, mode, time left, progress, the
// gate keys from the keymap, the waiting banner; the picker marks sequences. Hand-made snapshots.

#include <catch2/catch.hpp>

#include <string>

#include "snake/view/console_view.hpp"
#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

SequenceSpec stairs() {
  SequenceSpec q;
  q.name = "stairs";
  q.description = "climb one step of stair_height_mm";
  q.source_path = "gaits/stairs.toml";
  q.params.push_back({"stair_height_mm", 80.0, {40.0, 120.0, 5.0}});
  const char* names[] = {"approach", "lift head", "reach over", "push",
                         "coil",     "lift tail", "rest"};
  for (const char* n : names) {
    SequencePhase p;
    p.name = n;
    if (p.name == "approach") p.gait_name = "linear_progression";
    q.phases.push_back(p);
  }
  return q;
}

/// The view rig with the stairs sequence after its gaits and the gate keys bound as the shipped
/// keymap binds them.
struct SequenceRig : ViewRig {
  SequenceRig() {
    info.sources.push_back(sequence_source(stairs()));
    info.keys.push_back({"enter", "sequence.next", "a sequence waiting at a gate goes on", false});
    info.keys.push_back({"backspace", "sequence.back", "back to the previous keyframe", false});
    info.keys.push_back({"f", "sequence.pause", "pause the running sequence", false});
    info.keys.push_back({"X", "sequence.abort hold", "abandon the sequence", false});
  }
};

/// Running the stairs at phase 2/7 "lift head", keyframe 2/3.
LoopSnapshot on_stairs(const ViewRig& rig, SequenceMode mode) {
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.gait = 3;
  s.param_count = 1;
  s.param_value[0] = 80.0;
  s.param_target[0] = 80.0;
  s.lease_required = false;
  SequenceStatus& q = s.sequence;
  q.active = true;
  q.mode = mode;
  q.phase = 1;
  q.phase_count = 7;
  q.keyframe = 1;
  q.keyframe_count = 3;
  const std::string name = "lift head";
  std::copy(name.begin(), name.end(), q.phase_name.begin());
  q.phase_left_s = 1.24;
  q.progress = 0.42;
  q.can_back = true;
  return s;
}

TextCanvas screen(const ViewRig& rig, const LoopSnapshot& s, int w, int h,
                  const UiState& ui = UiState{}) {
  const ServoHistory history(16);
  TextCanvas c = render_console(rig.info, s, history, LogBook{}, ui, w, h);
  check_fits(c);
  return c;
}

}  // namespace

TEST_CASE("a running sequence shows its phase, keyframe, time left, progress and gate keys",
          "[view][sequence]") {
  SequenceRig rig;
  const LoopSnapshot s = on_stairs(rig, SequenceMode::Holding);
  const TextCanvas c = screen(rig, s, 80, 24);
  check_golden("sequence_80x24", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("SEQUENCE stairs"));
  CHECK_THAT(text, Contains("phase 2/7 lift head"));
  CHECK_THAT(text, Contains("keyframe 2/3"));
  CHECK_THAT(text, Contains("holding  1.2 s left"));
  CHECK_THAT(text, Contains("42%"));
  CHECK_THAT(text, Contains("enter next  bksp back  f pause  X abort"));  // the narrow panel
  CHECK_THAT(text, !Contains("WAITING"));
  // The larger screen has room for the sequence's parameter too.
  const TextCanvas big = screen(rig, s, 120, 40);
  check_golden("sequence_120x40", big.to_text());
  CHECK_THAT(big.to_text(), Contains("stair_height_mm"));
}

TEST_CASE("a sequence waiting at a gate says so in the panel and across the screen",
          "[view][sequence]") {
  SequenceRig rig;
  const LoopSnapshot s = on_stairs(rig, SequenceMode::Waiting);
  const TextCanvas c = screen(rig, s, 80, 24);
  check_golden("sequence_waiting_80x24", c.to_text());
  // The banner row under the status bar and the panel's mode row, both in reverse or warning.
  const int banner = 2;
  CHECK_THAT(c.row_text(banner), Contains("WAITING FOR YOU"));
  CHECK_THAT(c.row_text(banner), Contains("enter to go on"));
  CHECK_THAT(c.row_text(banner), Contains("backspace to step back"));
  CHECK(c.at(0, banner).role == Role::Warn);
  bool panel_row = false;
  for (int y = 3; y < 12; ++y) {
    if (c.row_text(y).find("WAITING FOR YOU: enter next  bksp back") == std::string::npos) {
      continue;
    }
    panel_row = true;
    CHECK(c.at(2, y).role == Role::Inverse);
  }
  CHECK(panel_row);
  // Nothing to go back to: the keys say only next.
  LoopSnapshot first = s;
  first.sequence.can_back = false;
  const TextCanvas f = screen(rig, first, 80, 24);
  CHECK_THAT(f.row_text(banner), !Contains("back"));
  // ASCII terminals get the same, in ASCII.
  rig.info.ascii = true;
  const TextCanvas a = screen(rig, s, 80, 24);
  check_golden("sequence_waiting_ascii_80x24", a.to_text());
  for (int y = 0; y < a.height(); ++y) {
    for (int x = 0; x < a.width(); ++x) CHECK(a.at(x, y).ch < 0x80);
  }
}

TEST_CASE("a gait phase names its gait and an operator-ended one says which key ends it",
          "[view][sequence]") {
  SequenceRig rig;
  LoopSnapshot s = on_stairs(rig, SequenceMode::Moving);
  s.sequence.phase = 0;
  const std::string name = "approach";
  s.sequence.phase_name.fill('\0');
  std::copy(name.begin(), name.end(), s.sequence.phase_name.begin());
  s.sequence.gait_phase = true;
  s.sequence.keyframe_count = 0;
  s.sequence.phase_left_s = -1.0;
  s.sequence.stretched = true;
  TextCanvas c(110, 9);
  draw_gait_panel(c, 0, 0, 44, 9, rig.info, s, UiState{});
  draw_gait_panel(c, 46, 0, 64, 9, rig.info, s, UiState{});
  check_fits(c);
  check_golden("sequence_gait_phase", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("gait phase: linear_progression"));
  CHECK_THAT(text, Contains("until you press enter"));
  CHECK_THAT(text, Contains("slowed to the joint speed"));
}

TEST_CASE("paused and done sequences say so, unbound gates are named by their action",
          "[view][sequence]") {
  SequenceRig rig;
  LoopSnapshot s = on_stairs(rig, SequenceMode::Paused);
  TextCanvas c(44, 9);
  draw_gait_panel(c, 0, 0, 44, 9, rig.info, s, UiState{});
  CHECK_THAT(c.to_text(), Contains("PAUSED: f resumes"));
  s.sequence.mode = SequenceMode::Done;
  s.sequence.progress = 1.0;
  draw_gait_panel(c, 0, 0, 44, 9, rig.info, s, UiState{});
  CHECK_THAT(c.to_text(), Contains("done: holding the last pose"));
  CHECK_THAT(c.to_text(), Contains("100%"));
  // Stopped at a gate: the gates do nothing until it runs again, and the panel says so.
  s.sequence.mode = SequenceMode::Waiting;
  s.state = MotionState::Armed;
  draw_gait_panel(c, 0, 0, 44, 9, rig.info, s, UiState{});
  CHECK_THAT(c.to_text(), Contains("not running: s starts it"));
  CHECK_THAT(c.to_text(), !Contains("WAITING"));
  s.state = MotionState::Running;
  // A keymap without the gate keys: the screen still says how to go on.
  SequenceRig bare;
  bare.info.keys = view_keys();
  s.sequence.mode = SequenceMode::Waiting;
  const TextCanvas w = screen(bare, s, 80, 24);
  CHECK_THAT(w.row_text(2), Contains("sequence.next"));
}

TEST_CASE("the picker lists sequences after the gaits, marked as sequences", "[view][sequence]") {
  SequenceRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  UiState ui;
  ui.overlay = Overlay::GaitPicker;
  ui.picker_cursor = 3;
  const TextCanvas c = screen(rig, s, 80, 24, ui);
  check_golden("picker_sequences_80x24", c.to_text());
  const int row = [&] {
    for (int y = 0; y < c.height(); ++y) {
      if (c.row_text(y).find("stairs") != std::string::npos) return y;
    }
    return -1;
  }();
  REQUIRE(row >= 0);
  CHECK_THAT(c.row_text(row), Contains("sequence"));
  CHECK_THAT(c.to_text(), Contains("gaits and sequences"));
}
