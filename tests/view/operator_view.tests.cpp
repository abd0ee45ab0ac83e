// The operator's views (issue 9): the full-screen log, pinned start-up findings, the servo
// cursor and its detail view, a fault banner that names its keys, the status line's notice and
// prompt, and the header, help, gait panel and ASCII fixes.

#include <catch2/catch.hpp>

#include <set>
#include <string>

#include "snake/view/console_view.hpp"
#include "view_fixtures.hpp"

using namespace snake;
using namespace snake::testing;
using Catch::Matchers::Contains;

namespace {

std::string row_of(const TextCanvas& c, std::string_view needle) {
  for (int y = 0; y < c.height(); ++y) {
    if (c.row_text(y).find(needle) != std::string::npos) return c.row_text(y);
  }
  return {};
}

int row_index(const TextCanvas& c, std::string_view needle) {
  for (int y = 0; y < c.height(); ++y) {
    if (c.row_text(y).find(needle) != std::string::npos) return y;
  }
  return -1;
}

/// The rows with their ends trimmed, joined by single spaces: text that wraps reads on.
std::string joined_rows(const TextCanvas& c) {
  std::string out;
  for (int y = 0; y < c.height(); ++y) {
    std::string row = c.row_text(y);
    row.erase(0, row.find_first_not_of(' '));
    row.erase(row.find_last_not_of(' ') + 1);
    out += row + " ";
  }
  return out;
}

/// The cell column where `needle` starts in the first row that holds it, or -1.
int col_of_text(const TextCanvas& c, std::string_view needle) {
  const int y = row_index(c, needle);
  if (y < 0) return -1;
  const std::string row = c.row_text(y);
  return text_width(std::string_view(row).substr(0, row.find(needle)));
}

/// A run's log: 300 lines, every tenth a warning, every 50th a fault, marks and actions.
LogBook long_run() {
  LogBook log;
  for (int k = 0; k < 300; ++k) {
    EventKind kind = EventKind::Info;
    std::string text = "tick line " + std::to_string(k);
    if (k % 50 == 7) {
      kind = EventKind::Fault;
      text = "fault line " + std::to_string(k);
    } else if (k % 10 == 3) {
      kind = EventKind::Warning;
      text = "warning line " + std::to_string(k);
    } else if (k % 25 == 11) {
      kind = EventKind::Mark;
      text = "mark line " + std::to_string(k);
    } else if (k % 20 == 5) {
      kind = EventKind::Action;
      text = "action line " + std::to_string(k);
    }
    log.add(log_event(1.0 + k, 100 + static_cast<std::uint64_t>(k), kind, text));
  }
  return log;
}

TextCanvas screen(const ViewRig& rig, const LoopSnapshot& s, const LogBook& log, const UiState& ui,
                  int w = 100, int h = 30, const ServoHistory* history = nullptr) {
  const ServoHistory empty(16);
  TextCanvas c = render_console(rig.info, s, history != nullptr ? *history : empty, log, ui, w, h);
  check_fits(c);
  return c;
}

LoopSnapshot overheated(const ViewRig& rig) {
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.state = MotionState::Fault;
  s.torque_on = true;
  s.fault_module = 6;
  ServoFeedback& f = s.feedback[6];
  f.hardware_error = static_cast<std::uint8_t>(dxl2::HardwareError::Overheating);
  f.alert = true;
  f.temperature_c = 72.0;
  const char* why = "servo id 7 (module 6) hardware error 0x04: reboot it with servo.reboot 7";
  std::snprintf(s.reason.data(), s.reason.size(), "%s", why);
  return s;
}

}  // namespace

// ---- 1. The full-screen log ----------------------------------------------------------------

TEST_CASE("the full-screen log scrolls back through the whole run and says where it is",
          "[view][log]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  const LogBook log = long_run();
  UiState ui;
  ui.overlay = Overlay::Log;
  const TextCanvas newest = screen(rig, s, log, ui);
  check_golden("log_view_100x30", newest.to_text());
  // 30 rows: the status bar, the box's borders, the keys' row and the status line leave 24.
  const std::size_t page = 24;
  CHECK(log_view_page(30) <= page);  // the console's page assumes the tallest banner
  const std::string newest_text = newest.to_text();
  CHECK_THAT(newest_text, Contains("tick line 299"));
  CHECK_THAT(newest_text, !Contains("tick line 200"));
  CHECK_THAT(newest_text, Contains("lines 277-300 of 300") && Contains("all"));
  // The keys that move it, from the keymap.
  CHECK_THAT(newest_text, Contains("pgup/pgdn") && Contains("L/esc close"));

  ui.log_scroll = 100;
  const std::string back = screen(rig, s, log, ui).to_text();
  CHECK_THAT(
      back, Contains("tick line 199") && !Contains("tick line 200 ") && !Contains("tick line 299"));
  CHECK_THAT(back, Contains("lines 177-200 of 300"));

  // Past the start it stops at the oldest line; the console's limit reaches it.
  ui.log_scroll = 100000;
  const std::string oldest = screen(rig, s, log, ui).to_text();
  CHECK_THAT(oldest, Contains("tick line 0") && Contains("lines 1-24 of 300"));
  ui.log_scroll = log_view_max_scroll(log, LogFilter::All, 100, 30);
  CHECK(ui.log_scroll >= 300 - page);
  CHECK_THAT(screen(rig, s, log, ui).to_text(), Contains("lines 1-24 of 300"));
  CHECK(log_view_lines(log, LogFilter::All, 100) == 300);
}

TEST_CASE("the log's filters pick faults, warnings with faults, actions or marks", "[view][log]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  const LogBook log = long_run();
  UiState ui;
  ui.overlay = Overlay::Log;
  ui.log_filter = LogFilter::Faults;
  const std::string faults = screen(rig, s, log, ui).to_text();
  CHECK_THAT(faults, Contains("fault line 7") && Contains("fault line 257"));
  CHECK_THAT(faults, !Contains("warning line") && !Contains("tick line"));
  CHECK_THAT(faults, Contains("faults") && Contains("of 6"));
  CHECK(log_view_lines(log, LogFilter::Faults, 100) == 6);

  ui.log_filter = LogFilter::Warnings;
  const std::string warnings = screen(rig, s, log, ui).to_text();
  CHECK_THAT(warnings, Contains("warning line 293") && Contains("fault line 257"));
  CHECK_THAT(warnings, !Contains("tick line") && !Contains("mark line"));
  CHECK(log_view_lines(log, LogFilter::Warnings, 100) == 36);

  ui.log_filter = LogFilter::Marks;
  const std::string marks = screen(rig, s, log, ui).to_text();
  CHECK_THAT(marks, Contains("mark line 286") && !Contains("action line"));
  ui.log_filter = LogFilter::Actions;
  CHECK_THAT(screen(rig, s, log, ui).to_text(),
             Contains("action line 285") && !Contains("mark line"));
  CHECK(log_filter_accepts(LogFilter::Warnings, EventKind::Fault));
  CHECK(!log_filter_accepts(LogFilter::Faults, EventKind::Warning));
  CHECK(log_filter_accepts(LogFilter::All, EventKind::Info));
}

TEST_CASE("the full-screen log wraps long lines and counts the wrapped lines", "[view][log]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  LogBook log;
  const std::string text =
      "the latency timer of /dev/ttyUSB0 is 16 ms: each read waits for it, so the loop cannot "
      "keep 100 Hz with 16 servos; run with --fix-latency or set it to 1 ms in "
      "/sys/bus/usb-serial/devices/ttyUSB0/latency_timer";
  log.add(log_event(0.0, 0, EventKind::Warning, text));
  log.add(log_event(1.0, 10, EventKind::Info, "short"));
  UiState ui;
  ui.overlay = Overlay::Log;
  const TextCanvas c = screen(rig, s, log, ui, 80, 24);
  std::string joined;
  for (int y = 0; y < c.height(); ++y) joined += c.row_text(y) + " ";
  std::size_t at = 0;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t end = std::min(text.find(' ', i), text.size());
    const std::string word = text.substr(i, end - i);
    at = joined.find(word, at);
    INFO(word);
    REQUIRE(at != std::string::npos);
    i = end + 1;
  }
  CHECK(log_view_lines(log, LogFilter::All, 80) >= 3);
}

// ---- 2. Start-up findings ------------------------------------------------------------------

TEST_CASE("start-up findings stay pinned above the log pane until acknowledged",
          "[view][findings]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  LogBook log;
  log.add(log_event(0.0, 0, EventKind::Info, "DRY RUN: 16 simulated servos"));
  log.add(log_event(0.0, 0, EventKind::Warning, "servo id 12 did not answer the ping"));
  log.add(log_event(0.0, 0, EventKind::Warning,
                    "the latency timer of /dev/ttyUSB0 is 16 ms: run with --fix-latency"));
  for (int k = 0; k < 40; ++k) {
    log.add(log_event(1.0 + k, 100 + static_cast<std::uint64_t>(k), EventKind::Action,
                      "later line " + std::to_string(k)));
  }
  CHECK(startup_findings(log) == std::vector<std::size_t>{1, 2});
  UiState ui;
  const TextCanvas c = screen(rig, s, log, ui, 80, 24);
  check_golden("findings_80x24", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("servo id 12 did not answer the ping"));
  CHECK_THAT(text, Contains("latency timer of /dev/ttyUSB0"));
  CHECK_THAT(text, Contains("later line 39"));  // the log pane still runs underneath
  CHECK_THAT(text, Contains("L opens the log"));
  CHECK(c.at(col_of_text(c, "servo id 12"), row_index(c, "servo id 12")).role == Role::Warn);
  ui.findings_acknowledged = true;
  CHECK_THAT(screen(rig, s, log, ui, 80, 24).to_text(), !Contains("servo id 12 did not answer"));
}

// ---- 3. The servo cursor and the detail view -----------------------------------------------

TEST_CASE("the servo table highlights the cursor's row and scrolls to keep it in view",
          "[view][servo]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  UiState ui;
  ui.servo_cursor = 3;
  TextCanvas c(100, 12);
  draw_servo_table(c, 0, 0, 100, 12, rig.info, s, ServoHistory(16), ui);
  const int row = row_index(c, "  3   4  L");
  REQUIRE(row > 0);
  CHECK(c.at(10, row).role == Role::Highlight);
  CHECK(c.at(10, row + 1).role != Role::Highlight);
  // A cursor past the rows shown brings its row into view (table_scroll follows the cursor).
  ui.servo_cursor = 14;
  TextCanvas d(100, 8);
  draw_servo_table(d, 0, 0, 100, 8, rig.info, s, ServoHistory(16), ui);
  const int r14 = row_index(d, " 14  15  V");
  REQUIRE(r14 > 0);
  CHECK(d.at(10, r14).role == Role::Highlight);
  ui.servo_cursor = 0;
  ui.table_scroll = 10;
  TextCanvas e(100, 8);
  draw_servo_table(e, 0, 0, 100, 8, rig.info, s, ServoHistory(16), ui);
  CHECK(row_index(e, "  0   1  V") > 0);
}

TEST_CASE("at 80 columns the detail view shortens names, never values or units", "[view][servo]") {
  ViewRig rig;
  LoopSnapshot s = overheated(rig);
  ServoDetails& d = s.details;
  d.module = 6;
  d.ok = true;
  d.read_at_s = 11.0;
  const ControlValue values[] = {
      {"Model Number", 1060, ""},       {"Baud Rate", 1000000, "baud"},
      {"Temperature Limit", 80, "C"},   {"Max Voltage Limit", 16, "V"},
      {"Current Limit", 2300, "mA"},    {"Min Position Limit", -180, "deg"},
      {"Hardware Error Status", 4, ""}, {"Profile Acceleration", 21454, "deg/s^2"}};
  for (const ControlValue& v : values) d.values[d.count++] = v;
  UiState ui;
  ui.servo_cursor = 6;
  ui.overlay = Overlay::ServoDetail;
  LogBook log;
  const TextCanvas c = screen(rig, s, log, ui, 80, 30);
  check_fits(c);
  for (const char* want :
       {"1060", "1000000 baud", "80 C", "16 V", "2300 mA", "-180 deg", "21454 deg/s^2"}) {
    CHECK_THAT(c.to_text(), Contains(want));
  }
}

TEST_CASE("the servo detail view shows every control-table value, the feedback and the history",
          "[view][servo]") {
  ViewRig rig;
  LoopSnapshot s = overheated(rig);
  s.feedback[6].timeouts = 3;
  s.feedback[6].crc_errors = 2;
  s.feedback[6].alerts = 5;
  s.feedback[6].torque_enabled = true;
  s.feedback[6].led_on = true;
  s.feedback[6].velocity_deg_s = 12.5;
  ServoDetails& d = s.details;
  d.module = 6;
  d.ok = true;
  d.read_at_s = 11.0;
  const ControlValue values[] = {
      {"Model Number", 1020, ""},          {"Firmware Version", 45, ""},
      {"Temperature Limit", 70, "C"},      {"Max Voltage Limit", 16, "V"},
      {"Min Voltage Limit", 9.5, "V"},     {"Current Limit", 2300, "mA"},
      {"Operating Mode", 3, ""},           {"Return Delay Time", 0, "us"},
      {"Position P Gain", 800, ""},        {"Max Position Limit", 180, "deg"},
      {"Min Position Limit", -180, "deg"}, {"Shutdown", 52, ""}};
  for (const ControlValue& v : values) d.values[d.count++] = v;
  LogBook log;
  log.add(log_event(3.0, 300, EventKind::Warning, "module 6 at 66 C (limit 70 C): derating"));
  log.add(log_event(4.0, 400, EventKind::Warning, "module 60 is not this one"));
  log.add(log_event(5.0, 500, EventKind::Warning, "servo id 17 is not this one either"));
  log.add(log_event(6.0, 600, EventKind::Fault, "FAULT: servo id 7 (module 6) hardware error"));
  UiState ui;
  ui.servo_cursor = 6;
  ui.overlay = Overlay::ServoDetail;
  const ServoHistory history = filled_history(s);
  const TextCanvas c = screen(rig, s, log, ui, 100, 30, &history);
  check_golden("servo_detail_100x30", c.to_text());
  const std::string text = c.to_text();
  CHECK_THAT(text, Contains("servo id 7") && Contains("module 6"));
  for (const ControlValue& v : values) {
    INFO(v.name);
    const std::string line = row_of(c, std::string(v.name));
    REQUIRE_FALSE(line.empty());
    if (!v.unit.empty()) CHECK_THAT(line, Contains(std::string(v.unit)));
  }
  CHECK_THAT(text, Contains("overheating"));  // the hardware error decoded
  CHECK_THAT(text, Contains("72.0") && Contains("12.5"));
  CHECK_THAT(text, Contains("3 timeouts 2 crc 5 alerts"));
  CHECK_THAT(text, Contains("LED on") && Contains("torque on"));
  CHECK_THAT(text, Contains("module 6 at 66 C") && Contains("FAULT: servo id 7"));
  CHECK_THAT(text, !Contains("module 60") && !Contains("servo id 17"));
  // Its sparkline: the history's blocks are drawn.
  CHECK_THAT(text, Contains("▁") || Contains("▂") || Contains("▃"));

  // Another servo's read is not shown as this one's: the view says how to read this one.
  ui.servo_cursor = 2;
  const std::string other = screen(rig, s, log, ui, 100, 30).to_text();
  CHECK_THAT(other, Contains("servo id 3") && !Contains("Temperature Limit"));
  CHECK_THAT(other, Contains("press I"));
}

// ---- 4. The fault banner names its keys ----------------------------------------------------

TEST_CASE("the fault banner of a servo's hardware error names the keys that fix it",
          "[view][banner]") {
  ViewRig rig;
  const LoopSnapshot s = overheated(rig);
  UiState ui;
  ui.servo_cursor = 2;
  for (const int w : {80, 100, 200}) {
    const TextCanvas c = screen(rig, s, LogBook{}, ui, w, w == 200 ? 50 : 24);
    const std::string text = joined_rows(c);
    INFO(text);
    // The whole reason, then what to press.
    CHECK_THAT(text, Contains("servo id 7 (module 6) hardware error 0x04: reboot it with"));
    CHECK_THAT(text, Contains("servo.reboot 7"));
    CHECK_THAT(text, Contains("select module 6 (k/j) and press b to reboot, then c to clear"));
  }
  // With the cursor on it already, no selecting.
  ui.servo_cursor = 6;
  CHECK_THAT(joined_rows(screen(rig, s, LogBook{}, ui, 100, 30)),
             Contains("press b to reboot it, then c to clear"));
  // Unbound: the action's name.
  ViewRig bare;
  bare.info.keys.erase(std::remove_if(bare.info.keys.begin(), bare.info.keys.end(),
                                      [](const KeyHelp& k) { return k.action == "servo.reboot"; }),
                       bare.info.keys.end());
  CHECK_THAT(screen(bare, s, LogBook{}, ui, 100, 30).to_text(), Contains("servo.reboot"));
}

// ---- 5. Stuck points -----------------------------------------------------------------------

TEST_CASE("the header follows the bus: a link that comes up later is named, plainly",
          "[view][header]") {
  ViewRig rig;
  rig.info.dry_run = false;
  rig.info.bus = "no bus";  // built at start-up, before the link came up
  rig.info.port = "/dev/ttyUSB0";
  LoopSnapshot s = sidewinding_snapshot(rig);
  s.bus.connected = true;
  s.bus.reconnects = 1;
  TextCanvas c(120, 2);
  draw_status_bar(c, 0, 0, 120, rig.info, s);
  CHECK_THAT(c.row_text(0), Contains("/dev/ttyUSB0") && !Contains("no bus"));
  CHECK(c.at(col_of_text(c, "/dev/ttyUSB0"), 0).role == Role::Normal);
  s.bus.connected = false;
  TextCanvas d(120, 2);
  draw_status_bar(d, 0, 0, 120, rig.info, s);
  CHECK_THAT(d.row_text(0), Contains("NO BUS"));
  CHECK(d.at(col_of_text(d, "NO BUS"), 0).role == Role::Fault);
  // A long port name gives way to the state badge, never the other way round.
  rig.info.port = "/dev/serial/by-id/usb-FTDI_FT232R_USB_UART_A50285BI-if00-port0";
  rig.info.bus = rig.info.port + " at 1000000 baud";
  s.bus.connected = true;
  TextCanvas narrow(80, 2);
  draw_status_bar(narrow, 0, 0, 80, rig.info, s);
  INFO(narrow.row_text(0));
  CHECK_THAT(narrow.row_text(0), Contains("DISARMED") && Contains("port0"));
  // The dry run's badge stands out.
  ViewRig dry;
  TextCanvas e(120, 2);
  draw_status_bar(e, 0, 0, 120, dry.info, sidewinding_snapshot(dry));
  CHECK(e.at(col_of_text(e, "DRY RUN"), 0).role == Role::Highlight);
}

TEST_CASE("no piece of the status line is cut to its label at 80 columns", "[view][header]") {
  ViewRig rig;
  rig.info.recording = "/tmp/runs/very-long-recording-name.csv";
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  s.overruns = 123;
  s.derate = 0.8;
  s.thermal_warning = true;
  s.current_warning = true;
  s.bus_errors_per_s = 12.0;
  s.bus.timeouts = 1234;
  s.bus.crc_errors = 56;
  s.bus.faults = 7;
  s.feedback[3].stale = true;
  s.state = MotionState::Stopping;
  std::snprintf(s.reason.data(), s.reason.size(), "%s", "servo id 9 read timeouts: 3 in a row");
  for (const int w : {80, 90, 100}) {
    TextCanvas c(w, 2);
    draw_status_bar(c, 0, 0, w, rig.info, s);
    const std::string line = c.row_text(1);
    INFO(line);
    // A label is drawn only with its value: the line never ends in one.
    const std::string trimmed = line.substr(0, line.find_last_not_of(' ') + 1);
    for (const std::string label : {"ovr", "overruns", "p99", "jitter p99", "bus", "derate",
                                    "clamp", "stop", "fb", "feedback", "input"}) {
      const bool ends_in_label =
          trimmed.size() >= label.size() &&
          trimmed.compare(trimmed.size() - label.size(), label.size(), label) == 0;
      INFO(label);
      CHECK_FALSE(ends_in_label);
    }
    if (line.find("ovr") != std::string::npos) CHECK_THAT(line, Contains("ovr 123"));
  }
}

TEST_CASE("parameter names are not cut at 120 columns", "[view][gait]") {
  ViewRig rig;
  GaitSpec& g = rig.gaits[0];  // as the shipped slithering gait: two-decimal steps
  g.axis(Axis::Vertical).base.temporal_freq_deg_s = -180.0;
  g.axis(Axis::Lateral).base.temporal_freq_deg_s = -90.0;
  g.tuning.push_back({"lateral.amplitude_scale_head", {0.0, 1.0, 0.05}});
  rig.info.sources[0].param_ranges.clear();
  for (const ParamRef& p : gait_params(g)) rig.info.sources[0].param_ranges.push_back(p.range);
  LoopSnapshot s = sidewinding_snapshot(rig);
  for (const std::size_t cursor : {3, 9, 13}) {
    UiState ui;
    ui.param_cursor = cursor;
    const TextCanvas c = screen(rig, s, LogBook{}, ui, 120, 40);
    for (int y = 2; y < 2 + 10; ++y) {
      INFO(c.row_text(y));
      CHECK_THAT(c.row_text(y), !Contains("…"));
    }
    const std::string& path = rig.info.sources[0].param_paths[cursor];
    INFO(path);
    CHECK_THAT(c.to_text(), Contains(path));
  }
}

TEST_CASE("every binding's chord, action and description can be read in the help", "[view][help]") {
  ViewRig rig;
  const LoopSnapshot s = sidewinding_snapshot(rig);
  for (const auto& [w, h] : std::vector<std::pair<int, int>>{{80, 24}, {100, 30}, {120, 40}}) {
    INFO(w << " x " << h);
    UiState ui;
    ui.overlay = Overlay::Help;
    const std::size_t last = help_max_scroll(rig.info, w, h);
    std::string seen;
    for (std::size_t k = 0; k <= last + 2; ++k) {
      ui.help_scroll = k;
      const TextCanvas c = screen(rig, s, LogBook{}, ui, w, h);
      if (k == 0) {
        if (last > 0) CHECK_THAT(c.to_text(), Contains("more"));
      }
      for (int y = 0; y < c.height(); ++y) seen += c.row_text(y) + "\n";
    }
    for (const KeyHelp& k : rig.info.keys) {
      INFO(k.action);
      CHECK_THAT(seen, Contains(k.action));
      std::size_t i = 0;
      while (i < k.description.size()) {
        const std::size_t end = std::min(k.description.find(' ', i), k.description.size());
        const std::string word = k.description.substr(i, end - i);
        CHECK_THAT(seen, Contains(word));
        i = end + 1;
      }
    }
  }
  CHECK(help_max_scroll(rig.info, 200, 60) == 0);
}

TEST_CASE("with ASCII every screen and overlay draws ASCII only", "[view][ascii]") {
  ViewRig rig;
  rig.info.ascii = true;
  rig.info.sources[1].description = "inchworm — a vertical wave at 30° amplitude → forward";
  LoopSnapshot s = overheated(rig);
  s.feedback[15].stale = true;
  s.details.module = 6;
  s.details.ok = true;
  s.details.values[0] = {"Temperature Limit", 70, "°C"};
  s.details.count = 1;
  add_event(s, 1.0, EventKind::Warning, "module 6 at 66 °C → derating… ●");
  LogBook log;
  log.add(log_event(0.0, 0, EventKind::Warning, "servo id 12 · did not answer"));  // pinned
  const LogBook rest = log_of(s);
  for (std::size_t i = 0; i < rest.size(); ++i) {
    const LogEntry& e = rest.at(i);
    log.add(log_event(e.t_s, e.tick, e.kind, e.text));
  }
  const ServoHistory history = filled_history(s);
  // A pad whose name is not ASCII, leading with its modifier held, and one SDL has no mapping
  // for, so that the input tester and the status bar draw every part they have.
  rig.info.gamepad.present = true;
  rig.info.gamepad.deadman = PadInput{PadInput::Kind::Button, 10};
  rig.info.gamepad.modifier = PadInput{PadInput::Kind::Button, 9};
  PadAxisBinding steer;
  steer.input = {PadInput::Kind::Axis, 2};
  steer.expo = 0.3;
  rig.info.gamepad.axes.push_back(steer);
  PadButtonBinding stop;
  stop.input = {PadInput::Kind::Button, 1};
  stop.command.action = ActionId::MotionEstop;
  stop.action_text = "motion.estop";
  rig.info.gamepad.buttons.push_back(stop);
  GamepadStatus pads;
  pads.enabled = true;
  PadState pad;
  pad.instance_id = 0;
  pad.name = "Manette sans fil — Éclair";
  pad.guid = "030000005e040000130b000011050000";
  pad.mapped = true;
  pad.power = PadPower::Low;
  pad.axes = {-0.6, 0.05, 0.7, -1.0, 0.4, 1.0};
  pad.buttons[1] = pad.buttons[9] = pad.buttons[10] = pad.buttons[20] = true;
  PadState raw;
  raw.instance_id = 4;
  raw.name = "Gamepad «rétro»";
  raw.raw_axes = {0.3, -0.9};
  raw.raw_buttons = {1, 0, 0};
  pads.pads = {pad, raw};
  pads.active_instance = 0;
  pads.layer = PadLayer::Modifier;
  pads.deadman_held = true;
  pads.warning = "pad battery low · charge it";
  for (const Overlay o : {Overlay::None, Overlay::Help, Overlay::GaitPicker, Overlay::Log,
                          Overlay::ServoDetail, Overlay::InputTester}) {
    for (const auto& [w, h] : std::vector<std::pair<int, int>>{{80, 24}, {200, 50}}) {
      UiState ui;
      ui.gamepad = pads;
      ui.overlay = o;
      ui.servo_cursor = 6;
      ui.notice = "gait running: press A again within 1 s to disarm";
      const TextCanvas c = screen(rig, s, log, ui, w, h, &history);
      for (int y = 0; y < c.height(); ++y) {
        for (int x = 0; x < c.width(); ++x) {
          INFO(static_cast<int>(o)
               << " " << w << " x " << h << " row " << y << ": " << c.row_text(y));
          REQUIRE(c.at(x, y).ch < 0x80);
        }
      }
    }
  }
  UiState ui;
  ui.prompt_active = true;
  ui.prompt_label = "mark: ";
  ui.prompt_text = "près du poteau";
  const TextCanvas c = screen(rig, s, log, ui, 80, 24, &history);
  for (int y = 0; y < c.height(); ++y) {
    for (int x = 0; x < c.width(); ++x) REQUIRE(c.at(x, y).ch < 0x80);
  }
}

// ---- 6. Notices and the prompt -------------------------------------------------------------

TEST_CASE(
    "the status line shows a guard's question and a typed mark, keeping the badge and "
    "the stop key",
    "[view][prompt]") {
  ViewRig rig;
  LoopSnapshot s = sidewinding_snapshot(rig);
  make_running(s);
  UiState ui;
  ui.notice = "gait running: press A again within 1 s to disarm";
  const TextCanvas c = screen(rig, s, LogBook{}, ui, 80, 24);
  check_golden("notice_80x24", c.to_text());
  const int y = row_index(c, ui.notice);
  REQUIRE(y >= 0);
  CHECK(c.at(col_of_text(c, "gait running: press A"), y).role == Role::Warn);
  CHECK_THAT(c.row_text(y), Contains("space STOP"));
  CHECK_THAT(c.to_text(), Contains("RUNNING"));

  ui.notice.clear();
  ui.prompt_active = true;
  ui.prompt_label = "mark: ";
  ui.prompt_text = "started to slip";
  const TextCanvas p = screen(rig, s, LogBook{}, ui, 80, 24);
  const int py = row_index(p, "mark: started to slip");
  REQUIRE(py >= 0);
  CHECK_THAT(p.row_text(py), Contains("space STOP"));
  // The cursor: an inverse cell right after the text.
  const int end = col_of_text(p, "mark: started to slip") + text_width("mark: started to slip");
  CHECK(p.at(end, py).role == Role::Inverse);
  CHECK_THAT(p.to_text(), Contains("RUNNING"));
  // A long text shows its end, where the typing is.
  ui.prompt_text = std::string(100, 'x') + "END";
  CHECK_THAT(screen(rig, s, LogBook{}, ui, 80, 24).to_text(), Contains("xxEND"));
}
