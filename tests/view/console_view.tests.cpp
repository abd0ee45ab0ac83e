// The console's views against golden files, plus the properties goldens cannot show (roles,
// clipping, sizes).
//
// Each golden file in tests/view/golden/ is exactly what a view renders: TextCanvas::to_text()
// and a final newline. After a deliberate change to a view, rewrite them with
//   SNAKE_UPDATE_GOLDEN=1 build/tests/view_tests
// then read them (and `git diff tests/view/golden`) by eye before committing: they are the spec.

#include "snake/view/console_view.hpp"

#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

constexpr char32_t kActual = U'●';
constexpr char32_t kHead = U'◉';

/// The status bar at 120 and at 80 columns, one above the other.
std::string status_text(const ConsoleInfo& info, const LoopSnapshot& s) {
  TextCanvas c(120, 5);
  draw_status_bar(c, 0, 0, 120, info, s);
  draw_status_bar(c, 0, 3, 80, info, s);
  check_fits(c);
  return c.to_text();
}

TextCanvas render_table(const ConsoleInfo& info, const LoopSnapshot& s, const ServoHistory& h,
                        int w = 110, int rows = 18, std::size_t scroll = 0) {
  TextCanvas c(w, rows);
  UiState ui;
  ui.table_scroll = scroll;
  ui.servo_cursor = scroll;  // the table keeps the cursor in view
  draw_servo_table(c, 0, 0, w, rows, info, s, h, ui);
  check_fits(c);
  return c;
}

/// The row of the canvas whose text holds `needle`, or -1.
int row_with(const TextCanvas& c, std::string_view needle) {
  for (int y = 0; y < c.height(); ++y) {
    if (c.row_text(y).find(needle) != std::string::npos) return y;
  }
  return -1;
}

/// The column where `needle` starts in row `y` (in cells), or -1.
int col_of(const TextCanvas& c, int y, std::string_view needle) {
  const std::string row = c.row_text(y);
  const auto at = row.find(needle);
  return at == std::string::npos ? -1 : text_width(std::string_view(row).substr(0, at));
}

/// Groups of consecutive rows that hold the measured body: the top view, then the side view.
std::vector<int> body_row_groups(const TextCanvas& c) {
  std::vector<int> groups;
  bool in_group = false;
  for (int y = 1; y + 1 < c.height(); ++y) {  // inside the box: its title names the glyphs
    bool body = false;
    for (int x = 0; x < c.width(); ++x)
      body = body || c.at(x, y).ch == kActual || c.at(x, y).ch == kHead;
    if (body && !in_group) groups.push_back(0);
    if (body) ++groups.back();
    in_group = body;
  }
  return groups;
}

LoopSnapshot pose(const ViewRig& rig, double vertical_deg, double lateral_deg) {
  LoopSnapshot s = sidewinding_snapshot(rig);
  for (std::size_t n = 0; n < rig.robot.module_count(); ++n) {
    const bool vertical = rig.robot.axis_of(n, Orientation::Upright) == Axis::Vertical;
    s.desired_deg[n] = s.goal_deg[n] = s.feedback[n].position_deg =
        vertical ? vertical_deg : lateral_deg;
  }
  return s;
}

std::string shape_text(const ConsoleInfo& info, const LoopSnapshot& s, TextCanvas* out = nullptr) {
  TextCanvas c(60, 12);
  draw_shape_view(c, 0, 0, 60, 12, info, s);
  check_fits(c);
  if (out != nullptr) *out = c;
  return c.to_text();
}

LoopSnapshot overheat_fault(const ViewRig& rig) {
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.state = MotionState::Fault;
  s.torque_on = true;
  ServoFeedback& f = s.feedback[6];
  f.hardware_error = static_cast<std::uint8_t>(dxl2::HardwareError::Overheating);
  f.alert = true;
  f.temperature_c = 72.0;
  const char* why = "servo id 7 (module 6) hardware error 0x04: reboot it with servo.reboot 7";
  std::snprintf(s.reason.data(), s.reason.size(), "%s", why);
  add_event(s, 12.3, EventKind::Warning, "module 6 at 66 C (limit 70 C): derating the gait");
  add_event(s, 12.34, EventKind::Fault,
            "FAULT: servo id 7 (module 6) hardware error 0x04: reboot it with servo.reboot 7 "
            "(holding; motion.clear_fault to recover)");
  return s;
}

}  // namespace

// ---- Status bar ----------------------------------------------------------------------------

TEST_CASE("the status bar of a disarmed dry run names the bus and the state", "[view]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  const std::string text = status_text(rig.info, s);
  check_golden("status_disarmed", text);
  CHECK_THAT(text, Contains("DRY RUN: 16 simulated servos") && Contains("DISARMED"));
  TextCanvas c(120, 2);
  draw_status_bar(c, 0, 0, 120, rig.info, s);
  const int x = col_of(c, 0, "DISARMED");
  REQUIRE(x > 0);
  CHECK(c.at(x, 0).role == Role::Inverse);
  CHECK(c.at(x - 1, 0).role == Role::Inverse);  // the badge is padded, not just the word
}

TEST_CASE("the status bar of a run with a held start shows the lease and the lamps", "[view]") {
  ViewRig rig;
  rig.info.recording = "runs/0412.csv";
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.derate = 0.75;
  s.thermal_warning = true;
  s.bus.timeouts = 3;
  const std::string text = status_text(rig.info, s);
  check_golden("status_running", text);
  CHECK_THAT(text, Contains("RUNNING") && Contains("240 ms") && Contains("x0.75") &&
                       Contains("rec runs/0412.csv") && Contains("98/100 Hz"));
}

TEST_CASE("the status bar of a fault shows the state and its reason", "[view]") {
  ViewRig rig;
  const LoopSnapshot s = overheat_fault(rig);
  const std::string text = status_text(rig.info, s);
  check_golden("status_fault", text);
  CHECK_THAT(text, Contains("FAULT") && Contains("stop yes: servo id 7 hardware"));
}

TEST_CASE("the badge names every state in capitals", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  const auto [state, word] = GENERATE(table<MotionState, std::string>({
      {MotionState::Disarmed, "DISARMED"},
      {MotionState::Armed, "ARMED"},
      {MotionState::Running, "RUNNING"},
      {MotionState::Stopping, "STOPPING"},
      {MotionState::Fault, "FAULT"},
      {MotionState::EStop, "STOP"},
  }));
  s.state = state;
  TextCanvas c(80, 2);
  draw_status_bar(c, 0, 0, 80, rig.info, s);
  const int x = col_of(c, 0, " " + word + " ");
  INFO(c.to_text());
  REQUIRE(x >= 0);
  for (int k = 0; k < static_cast<int>(word.size()) + 2; ++k)
    CHECK(c.at(x + k, 0).role == Role::Inverse);
}

// ---- Servo table ---------------------------------------------------------------------------

TEST_CASE("the servo table shows every module of a normal run", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  const ServoHistory h = filled_history(s);
  const TextCanvas c = render_table(rig.info, s, h);
  check_golden("table_normal", c.to_text());
  CHECK(row_with(c, "more") == -1);
  // Module 4 was clamped: its goal is marked, and its flags say so.
  const int y = 1 + 4;
  CHECK_THAT(c.row_text(y), Contains("CLAMP"));
  CHECK(c.at(col_of(c, 0, "goal"), y).role == Role::Warn);
  // Module 14 lags by several degrees: its sparkline shows it in the warning role.
  bool warned = false;
  for (int x = 82; x < c.width(); ++x) warned = warned || c.at(x, 1 + 14).role == Role::Warn;
  CHECK(warned);
}

TEST_CASE("a stale servo keeps its last reading dimmed and a never read one shows dashes",
          "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.feedback[3].stale = true;  // read before, silent now
  s.feedback[15].stale = true;
  s.feedback[15].ever_read = false;
  s.feedback[15].position_deg = 0.0;
  s.feedback_ok = false;
  const ServoHistory h = filled_history(s);
  const TextCanvas c = render_table(rig.info, s, h);
  check_golden("table_stale", c.to_text());
  const std::string row3 = c.row_text(1 + 3), row15 = c.row_text(1 + 15);
  CHECK_THAT(row3, Contains("STALE"));
  CHECK_THAT(row3, !Contains("--"));
  CHECK_THAT(row15, Contains("STALE") && Contains("--"));
  const int actual_x = col_of(c, 0, "actual") + 2;
  CHECK(c.at(actual_x, 1 + 3).role == Role::Stale);
  CHECK(c.at(actual_x, 1 + 2).role == Role::Normal);
}

TEST_CASE("a servo with an overheating error shows the decoded error on its row", "[view]") {
  ViewRig rig;
  const LoopSnapshot s = overheat_fault(rig);
  const TextCanvas c = render_table(rig.info, s, ServoHistory(16));
  check_golden("table_overheat", c.to_text());
  const int y = 1 + 6;
  CHECK_THAT(c.row_text(y), Contains("HOT OVERHEAT ALERT"));
  const int x = col_of(c, y, "OVERHEAT");
  CHECK(c.at(x, y).role == Role::Fault);
  CHECK(c.at(col_of(c, 0, "°C") + 1, y).role == Role::Fault);
}

TEST_CASE("a hot servo is flagged HOT and a warm one WARM", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.feedback[13].temperature_c = 61.0;  // warm from 60 C (limit 70 - 10)
  s.feedback[14].temperature_c = 66.5;  // hot from 65 C (limit 70 - 5)
  s.feedback[12].current_ma = 1300.0;   // above 80 % of the 1500 mA limit
  const TextCanvas c = render_table(rig.info, s, filled_history(s));
  check_golden("table_hot", c.to_text());
  CHECK_THAT(c.row_text(1 + 13), Contains("WARM"));
  CHECK_THAT(c.row_text(1 + 14), Contains("HOT"));
  const int temp_x = col_of(c, 0, "°C") + 1;
  CHECK(c.at(temp_x, 1 + 13).role == Role::Warn);
  CHECK(c.at(temp_x, 1 + 14).role == Role::Fault);
  CHECK(c.at(temp_x, 1 + 12).role == Role::Normal);
  CHECK(c.at(col_of(c, 0, "mA") + 1, 1 + 12).role == Role::Warn);
}

TEST_CASE("the servo table of a 64-module robot scrolls and says how many rows are hidden",
          "[view]") {
  ViewRig rig(64);
  const LoopSnapshot s = sidewinding_snapshot(rig);
  const TextCanvas c = render_table(rig.info, s, filled_history(s), 110, 12, 20);
  check_golden("table_scrolled_64", c.to_text());
  CHECK_THAT(c.row_text(0), Contains("20 above"));
  CHECK_THAT(c.row_text(1), Contains(" 20  21"));
  CHECK_THAT(c.row_text(11), Contains("34 more (pgdn scrolls)"));
}

TEST_CASE("the table scroll is clamped so the last page is full", "[view]") {
  ViewRig rig(64);
  const LoopSnapshot s = sidewinding_snapshot(rig);
  const TextCanvas c = render_table(rig.info, s, ServoHistory(64), 110, 12, 1000);
  CHECK_THAT(c.row_text(11), Contains(" 63  64"));
  CHECK(row_with(c, "more") == -1);
  CHECK_THAT(c.row_text(0), Contains("53 above"));
}

// ---- Gait panel ----------------------------------------------------------------------------

TEST_CASE("the gait panel shows the ramping parameter under the cursor with its target", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  UiState ui;
  ui.param_cursor = 10;  // lateral.amplitude_deg, ramping 31.4 -> 35.0
  TextCanvas c(110, 12);
  draw_gait_panel(c, 0, 0, 44, 9, rig.info, s, ui);
  draw_gait_panel(c, 46, 0, 64, 12, rig.info, s, ui);
  check_fits(c);
  check_golden("gait_panel_ramping", c.to_text());
  const int y = row_with(c, "31.4");
  REQUIRE(y > 0);
  CHECK_THAT(c.row_text(y), Contains("lat") && Contains("31.4 → 35.0"));
  CHECK(c.at(1, y).ch == U'▶');
  CHECK(c.at(3, y).role == Role::Highlight);
  CHECK_THAT(c.row_text(7), Contains("range [0, 60]  step 1  +/- adjust"));
}

// ---- Shape view ----------------------------------------------------------------------------

TEST_CASE("the shape of a straight body is a straight line in both views", "[view]") {
  ViewRig rig;
  TextCanvas c(1, 1);
  check_golden("shape_straight", shape_text(rig.info, pose(rig, 0.0, 0.0), &c));
  CHECK(body_row_groups(c) == std::vector<int>{1, 1});
  CHECK_THAT(c.to_text(), Contains("0.91 m"));  // 16 modules of 57 mm, straight
}

TEST_CASE("a constant lateral arc curves in the top view and stays straight in the side view",
          "[view]") {
  ViewRig rig;
  TextCanvas c(1, 1);
  check_golden("shape_lateral_arc", shape_text(rig.info, pose(rig, 0.0, 20.0), &c));
  const std::vector<int> groups = body_row_groups(c);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0] > 2);
  CHECK(groups[1] == 1);
}

TEST_CASE("a constant vertical arc curves in the side view", "[view]") {
  ViewRig rig;
  TextCanvas c(1, 1);
  check_golden("shape_vertical_arc", shape_text(rig.info, pose(rig, 15.0, 0.0), &c));
  const std::vector<int> groups = body_row_groups(c);
  REQUIRE(groups.size() == 2);
  CHECK(groups[0] == 1);
  CHECK(groups[1] > 2);
}

TEST_CASE("the shape view draws the desired body alone until every servo was read", "[view]") {
  ViewRig rig;
  LoopSnapshot s = pose(rig, 0.0, 20.0);
  s.feedback[2].ever_read = false;
  TextCanvas c(1, 1);
  shape_text(rig.info, s, &c);
  CHECK(body_row_groups(c).size() == 2);  // the head marks, one per view
  int desired = 0, actual = 0;
  for (int y = 1; y + 1 < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      desired += c.at(x, y).ch == U'·' ? 1 : 0;
      actual += c.at(x, y).ch == kActual ? 1 : 0;
    }
  }
  CHECK(desired > 40);
  CHECK(actual == 0);
  CHECK_THAT(c.to_text(), Contains("no readings yet"));
}

// ---- Log pane ------------------------------------------------------------------------------

TEST_CASE("the log pane shows the newest events with their kinds", "[view]") {
  ViewRig rig;
  LoopSnapshot s = overheat_fault(rig);
  for (int k = 0; k < 30; ++k) add_event(s, 20.0 + k, EventKind::Info, "tick " + std::to_string(k));
  add_event(s, 51.24, EventKind::Mark, "started to slip");
  TextCanvas c(80, 3);
  draw_log(c, 0, 0, 80, 3, log_of(s));
  CHECK(c.to_text() ==
        "   48.0s info    tick 28\n"
        "   49.0s info    tick 29\n"
        "   51.2s mark    started to slip");
  CHECK(c.at(20, 2).role == Role::Highlight);
  TextCanvas f(200, 2);
  draw_log(f, 0, 0, 200, 2, log_of(overheat_fault(rig)));
  CHECK(f.at(20, 1).role == Role::Fault);
  CHECK(f.at(20, 0).role == Role::Warn);
}

TEST_CASE("a log message longer than the pane wraps and is never cut", "[view]") {
  ViewRig rig;
  LoopSnapshot s = overheat_fault(rig);
  const std::string text =
      "the servo adapter's latency timer is 16 ms, too slow for this rate: run with "
      "--fix-latency or set it to 1 ms in /sys/bus/usb-serial/devices/ttyUSB0/latency_timer";
  add_event(s, 3.0, EventKind::Warning, text);
  TextCanvas c(60, 6);
  draw_log(c, 0, 0, 60, 6, log_of(s));
  const std::string shown = c.to_text();
  // Every word of the message is on screen, in order, across the lines.
  std::string joined;
  std::size_t at = 0;
  for (int row = 0; row < 6; ++row) {
    const std::size_t end = shown.find('\n', at);
    const std::string line = shown.substr(at, end == std::string::npos ? end : end - at);
    if (line.size() > 17) joined += line.substr(17);
    at = end == std::string::npos ? shown.size() : end + 1;
  }
  // Compared without spaces: a line break may stand where a space was.
  auto squeeze = [](std::string t) {
    t.erase(std::remove(t.begin(), t.end(), ' '), t.end());
    return t;
  };
  CHECK_THAT(squeeze(joined), Contains(squeeze(text)));
}

// ---- Whole screens -------------------------------------------------------------------------

TEST_CASE("the full screen at 80 x 24 fits every part", "[view]") {
  ViewRig rig;
  rig.info.recording = "runs/0412.csv";
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  UiState ui;
  ui.param_cursor = 10;
  const TextCanvas c = render_console(rig.info, s, filled_history(s), log_of(s), ui, 80, 24);
  check_fits(c);
  check_golden("screen_80x24", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("RUNNING") && Contains("gait: sidewinding") && Contains("shape") &&
                       Contains("desired") && Contains("flags") && Contains("more") &&
                       Contains("lateral.amplitude_deg 29 -> 35") && Contains("? help"));
}

TEST_CASE("the full screen at 200 x 50 shows every module with sparklines", "[view]") {
  ViewRig rig;
  rig.info.recording = "runs/0412.csv";
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  UiState ui;
  ui.param_cursor = 10;
  const TextCanvas c = render_console(rig.info, s, filled_history(s), log_of(s), ui, 200, 50);
  check_fits(c);
  check_golden("screen_200x50", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, !Contains("more") && Contains("|err| recent") && Contains("█"));
  const int header = row_with(c, "desired    goal");
  REQUIRE(header > 0);
  CHECK_THAT(c.row_text(header + 16), Contains("  15  16"));
  CHECK_THAT(text, Contains("DRY RUN: 16 simulated servos: observing only until armed"));
}

TEST_CASE("a fault screen at 80 x 24 shows the reason in full in a banner", "[view]") {
  ViewRig rig;
  const LoopSnapshot s = overheat_fault(rig);
  const TextCanvas c = render_console(rig.info, s, ServoHistory(16), log_of(s), UiState{}, 80, 24);
  check_fits(c);
  check_golden("screen_fault_80x24", c.to_text());
  // The badge says FAULT; the banner gives the whole reason, even at 80 columns.
  CHECK_THAT(c.row_text(0), Contains(" FAULT "));
  CHECK_THAT(c.row_text(2),
             Contains("servo id 7 (module 6) hardware error 0x04: reboot it with servo.reboot 7"));
  CHECK(c.at(3, 2).role == Role::Fault);
  CHECK_THAT(c.to_text(), Contains("OVERHEAT"));
}

TEST_CASE("a terminal smaller than 80 x 24 gets a centred message", "[view]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  const TextCanvas c = render_console(rig.info, s, ServoHistory(16), log_of(s), UiState{}, 60, 20);
  check_golden("too_small_60x20", c.to_text());
  CHECK(c.row_text(9) ==
        std::string(9, ' ') + "terminal too small: 60 x 20, need 80 x 24" + std::string(10, ' '));
  const auto [w, h] =
      GENERATE(table<int, int>({{79, 24}, {80, 23}, {30, 5}, {12, 2}, {1, 1}, {0, 0}}));
  const TextCanvas small =
      render_console(rig.info, s, ServoHistory(16), log_of(s), UiState{}, w, h);
  check_fits(small);
  if (w >= 30) CHECK_THAT(small.to_text(), Contains("terminal too small"));
  CHECK_THAT(small.to_text(), !Contains("DISARMED"));
}

TEST_CASE("the ASCII mode draws with ASCII characters only", "[view]") {
  ViewRig rig;
  rig.info.ascii = true;
  rig.info.footer = "? help  space STOP  a arm  s start  x stop  g gait  q quit";
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.feedback[15].stale = true;
  UiState ui;
  ui.param_cursor = 10;
  const TextCanvas c = render_console(rig.info, s, filled_history(s), log_of(s), ui, 80, 24);
  check_golden("screen_ascii_80x24", c.to_text());
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) {
      INFO("cell " << x << ", " << y << ": row " << c.row_text(y));
      REQUIRE(c.at(x, y).ch < 0x80);
    }
  }
  ui.overlay = Overlay::Help;
  const TextCanvas help = render_console(rig.info, s, filled_history(s), log_of(s), ui, 120, 40);
  for (int y = 0; y < help.height(); ++y) {
    for (int x = 0; x < help.width(); ++x) REQUIRE(help.at(x, y).ch < 0x80);
  }
}

TEST_CASE("the help overlay lists every binding with hold bindings marked", "[view]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  UiState ui;
  ui.overlay = Overlay::Help;
  const TextCanvas c = render_console(rig.info, s, ServoHistory(16), log_of(s), ui, 80, 24);
  check_fits(c);
  check_golden("help_80x24", c.to_text());
  CHECK_THAT(c.to_text(), Contains("(hold)") && Contains("? closes"));
  // With room, every binding gets its chord, its action and its description on one line.
  const TextCanvas wide = render_console(rig.info, s, ServoHistory(16), log_of(s), ui, 200, 50);
  check_fits(wide);
  for (const KeyHelp& k : rig.info.keys) {
    const int y = row_with(wide, k.description);
    INFO(k.description);
    REQUIRE(y > 0);
    CHECK_THAT(wide.row_text(y), Contains(" " + k.chord + " ") && Contains(k.action));
    CHECK((wide.row_text(y).find("(hold)") != std::string::npos) == k.hold);
  }
}

TEST_CASE("the gait picker marks the cursor and the gait in use", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  UiState ui;
  ui.overlay = Overlay::GaitPicker;
  ui.picker_cursor = 2;
  const TextCanvas c = render_console(rig.info, s, ServoHistory(16), log_of(s), ui, 80, 24);
  check_fits(c);
  check_golden("picker_80x24", c.to_text());
  const int in_use = row_with(c, "● sidewinding");
  const int cursor = row_with(c, "▶   rolling");
  REQUIRE(in_use > 0);
  REQUIRE(cursor == in_use + 2);
  CHECK(c.at(col_of(c, cursor, "rolling"), cursor).role == Role::Highlight);
  CHECK_THAT(c.row_text(cursor + 1), Contains("up/down choose  s confirm  g close"));
}

TEST_CASE("the gait picker says whose gait each is when not all are shipped", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  UiState ui;
  ui.overlay = Overlay::GaitPicker;
  ui.picker_cursor = 2;  // neither row checked below: the cursor's row is all highlight
  for (SourceInfo& src : rig.info.sources) src.origin = "shipped";
  // All from one folder: no column (the golden above stays as it was).
  const TextCanvas same = render_console(rig.info, s, ServoHistory(16), log_of(s), ui, 100, 30);
  CHECK(row_with(same, "shipped") < 0);
  rig.info.sources.at(1).origin = "user";
  const std::string mine = rig.info.sources.at(1).name;
  const TextCanvas mixed = render_console(rig.info, s, ServoHistory(16), log_of(s), ui, 100, 30);
  check_fits(mixed);
  const int y = row_with(mixed, mine + " ");
  REQUIRE(y > 0);
  CHECK_THAT(mixed.row_text(y), Contains("user"));
  CHECK(mixed.at(col_of(mixed, y, "user"), y).role == Role::Title);
  const int other = row_with(mixed, "shipped");
  REQUIRE(other > 0);
  CHECK(other != y);
  CHECK(mixed.at(col_of(mixed, other, "shipped"), other).role == Role::Dim);
}

TEST_CASE("no render has a line wider than the terminal", "[view]") {
  ViewRig rig(GENERATE(as<std::size_t>{}, 1, 8, 16, 64));
  rig.info.ascii = GENERATE(false, true);
  rig.info.recording = "a/very/long/path/to/the/recordings/of/this/session/run-0412.csv";
  LoopSnapshot s = sidewinding_snapshot(rig);
  if (rig.robot.module_count() >= 8) {
    s = overheat_fault(rig);
    make_running(s);
  }
  s.state = MotionState::Fault;
  std::snprintf(s.reason.data(), s.reason.size(), "%s", std::string(150, 'r').c_str());
  s.on_side = true;
  s.blending = true;
  s.bus.crc_errors = 12345678;
  s.overruns = 42;
  const ServoHistory h = filled_history(s);
  GamepadStatus pads;  // one pad leading with a warning: the status bar and the tester draw it
  pads.enabled = true;
  PadState pad;
  pad.instance_id = 2;
  pad.name = std::string(90, 'n');
  pad.guid = std::string(32, '0');
  pad.mapped = true;
  pad.power = PadPower::Empty;
  pads.pads = {pad, pad};
  pads.pads[1].instance_id = 3;
  pads.pads[1].mapped = false;
  pads.pads[1].raw_buttons.assign(40, 1);
  pads.pads[1].raw_axes.assign(12, -1.0);
  pads.active_instance = 2;
  pads.layer = PadLayer::Modifier;
  pads.warning = std::string(120, 'w');
  for (const Overlay overlay :
       {Overlay::None, Overlay::Help, Overlay::GaitPicker, Overlay::InputTester}) {
    for (const auto& [w, ht] : std::vector<std::pair<int, int>>{
             {80, 24}, {81, 25}, {100, 32}, {120, 40}, {200, 50}, {300, 80}, {80, 60}, {250, 24}}) {
      UiState ui;
      ui.overlay = overlay;
      if (overlay == Overlay::InputTester) ui.gamepad = pads;
      ui.param_cursor = 17;
      ui.table_scroll = 5;
      const TextCanvas c = render_console(rig.info, s, h, log_of(s), ui, w, ht);
      INFO(w << " x " << ht);
      REQUIRE(c.width() == w);
      REQUIRE(c.height() == ht);
      check_fits(c);
      CHECK_THAT(c.row_text(0), Contains("FAULT"));
    }
  }
}

TEST_CASE("each piece draws nothing outside its rectangle", "[view]") {
  ViewRig rig;
  LoopSnapshot s = overheat_fault(rig);
  make_running(s);
  const ServoHistory h = filled_history(s);
  UiState ui;
  const auto [w, ht] = GENERATE(table<int, int>({{100, 20}, {30, 6}, {12, 3}, {3, 2}}));
  const int x0 = 7, y0 = 4;
  auto check_inside = [&](auto&& draw) {
    TextCanvas c(130, 40);
    c.fill(0, 0, 130, 40, U'#', Role::Dim);
    draw(c);
    for (int y = 0; y < c.height(); ++y) {
      for (int x = 0; x < c.width(); ++x) {
        const bool inside = x >= x0 && x < x0 + w && y >= y0 && y < y0 + ht;
        if (inside) continue;
        INFO("outside at " << x << ", " << y);
        REQUIRE(c.at(x, y).ch == U'#');
      }
    }
  };
  check_inside([&](TextCanvas& c) { draw_gait_panel(c, x0, y0, w, ht, rig.info, s, ui); });
  check_inside([&](TextCanvas& c) { draw_servo_table(c, x0, y0, w, ht, rig.info, s, h, ui); });
  check_inside([&](TextCanvas& c) { draw_shape_view(c, x0, y0, w, ht, rig.info, s); });
  check_inside([&](TextCanvas& c) { draw_log(c, x0, y0, w, ht, log_of(s)); });
  check_inside([&](TextCanvas& c) { draw_help(c, x0, y0, w, ht, rig.info, ui); });
  check_inside([&](TextCanvas& c) { draw_log_view(c, x0, y0, w, ht, rig.info, log_of(s), ui); });
  check_inside(
      [&](TextCanvas& c) { draw_servo_detail(c, x0, y0, w, ht, rig.info, s, h, log_of(s), ui); });
  check_inside([&](TextCanvas& c) { draw_gait_picker(c, x0, y0, w, ht, rig.info, s, ui); });
  if (ht >= 2) check_inside([&](TextCanvas& c) { draw_status_bar(c, x0, y0, w, rig.info, s); });
  // The dry run's world: the shape on the ground, the world view with a trail that runs off it.
  LoopSnapshot ground = s;
  ground.world = straight_at(rig.robot, 0.3, -0.2, 140.0);
  ServoHistory walked(16);
  for (int k = 0; k < 40; ++k) {
    ground.world.t_s = k;
    ground.world.x_m = 0.3 - 0.5 * (39 - k);
    walked.add(ground);
  }
  check_inside([&](TextCanvas& c) { draw_shape_view(c, x0, y0, w, ht, rig.info, ground); });
  check_inside([&](TextCanvas& c) { draw_world_view(c, x0, y0, w, ht, rig.info, ground, walked); });
  if (ht >= 2) {
    check_inside([&](TextCanvas& c) { draw_status_bar(c, x0, y0, w, rig.info, ground); });
  }
}

// ---- Servo history -------------------------------------------------------------------------

TEST_CASE("servo history returns the newest samples oldest first and skips stale readings",
          "[view]") {
  LoopSnapshot s = sized_snapshot(2, 0);
  ServoHistory h(2);
  CHECK(h.recent(0, 10).empty());
  for (int k = 0; k < 100; ++k) {
    s.goal_deg = {static_cast<double>(k), 0.0};
    s.feedback[0].position_deg = 0.0;
    s.feedback[0].stale = false;
    s.feedback[1].stale = k % 2 == 1;  // every other reading is old
    s.feedback[1].position_deg = -static_cast<double>(k);
    h.add(s);
  }
  CHECK(h.recent(0, 3) == std::vector<double>{97.0, 98.0, 99.0});
  CHECK(h.recent(0, 1000).size() == ServoHistory::kSamples);
  CHECK(h.recent(0, 1000).front() == 36.0);
  CHECK(h.recent(1, 2) == std::vector<double>{96.0, 98.0});
  CHECK(h.recent(5, 2).empty());
}

// ---- Banners: what the operator must see first ----------------------------------------------

TEST_CASE("a control loop silent for 250 ms is shown as stalled, over any other banner", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  UiState ui;
  ui.loop_silent_s = 0.2;  // not yet
  CHECK_THAT(render_console(rig.info, s, filled_history(s), log_of(s), ui, 80, 24).to_text(),
             !Contains("STALLED"));
  ui.loop_silent_s = 0.3;
  s.state = MotionState::Fault;  // the stall outranks even a fault: every value shown is old
  const std::string text =
      render_console(rig.info, s, filled_history(s), log_of(s), ui, 80, 24).to_text();
  CHECK_THAT(text, Contains("CONTROL LOOP STALLED: no tick for 300 ms"));
}

TEST_CASE("why arming is refused is on screen while disarmed", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.state = MotionState::Disarmed;
  s.arm_block.fill('\0');
  const std::string reason = "servo id 3 is model 1060, the profile says xm430-w350";
  std::copy(reason.begin(), reason.end(), s.arm_block.begin());
  const std::string text =
      render_console(rig.info, s, filled_history(s), log_of(s), UiState{}, 100, 30).to_text();
  CHECK_THAT(text, Contains("cannot arm: servo id 3 is model 1060"));
}

TEST_CASE("lost commands and a failed recording get a banner", "[view]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.commands_refused = 4;
  CHECK_THAT(
      render_console(rig.info, s, filled_history(s), log_of(s), UiState{}, 100, 30).to_text(),
      Contains("4 commands lost: the command queue was full"));
  s.recording_failed = true;
  CHECK_THAT(
      render_console(rig.info, s, filled_history(s), log_of(s), UiState{}, 100, 30).to_text(),
      Contains("RECORDING FAILED"));
}
