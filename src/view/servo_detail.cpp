// The detail view of the selected servo: its feedback, its control table as last read, its
// tracking-error sparkline and the log lines about it.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

constexpr int kFeedbackWidth = 40;  ///< the left column: "errors      3 timeouts 2 crc 5 alerts"
constexpr int kValueColumnMin = 30;
constexpr int kHistoryMin = 3;  ///< log lines about the servo shown at least (when it has some)

/// A value as the control table holds it: whole numbers without decimals.
std::string value_text(double v) {
  if (!std::isfinite(v)) return view::fixed(v, 0);
  if (std::abs(v - std::round(v)) < 1e-9) return view::fixed(v, 0);
  return view::fixed(v, std::abs(v) < 10.0 ? 2 : 1);
}

/// Whether `text` names `word` followed by `number` as a whole number ("module 6", not
/// "module 60").
bool mentions(std::string_view text, std::string_view word, long long number) {
  const std::string needle = view::cat({word, " ", view::integer(number)});
  for (std::size_t at = text.find(needle); at != std::string_view::npos;
       at = text.find(needle, at + 1)) {
    const std::size_t end = at + needle.size();
    const bool digit_before = at > 0 && text[at - 1] >= '0' && text[at - 1] <= '9';
    const bool digit_after = end < text.size() && text[end] >= '0' && text[end] <= '9';
    if (!digit_before && !digit_after) return true;
  }
  return false;
}

struct Line {
  std::string label, value;
  Role role = Role::Normal;
};

std::vector<Line> feedback_lines(const ConsoleInfo& info, const LoopSnapshot& s, std::size_t m) {
  const ServoFeedback& f = s.feedback[m];
  const std::string deg = info.ascii ? " deg" : " °";
  auto num = [](double v, int d) { return view::fixed(v, d); };
  std::vector<Line> out;
  const Role reading = f.stale ? Role::Stale : Role::Normal;
  if (!f.ever_read) {
    out.push_back({"reading", "never read", Role::Stale});
  } else {
    const double age = f.last_ok_s >= 0.0 ? std::max(0.0, s.t_s - f.last_ok_s) : -1.0;
    out.push_back(
        {"reading",
         f.stale ? view::cat({"STALE (last good ", num(age, 1), " s ago)"}) : std::string("fresh"),
         f.stale ? Role::Stale : Role::Ok});
  }
  if (f.implausible) out.push_back({"", "IMPLAUSIBLE reading: not trusted", Role::Fault});
  if (m < s.goal_deg.size()) {
    out.push_back({"position",
                   view::cat({num(f.position_deg, 1), deg, " (goal ", num(s.goal_deg[m], 1), ")"}),
                   reading});
  }
  out.push_back({"velocity", view::cat({num(f.velocity_deg_s, 1), deg, "/s"}), reading});
  if (f.current_sensed) {
    out.push_back({"current", view::cat({num(f.current_ma, 0), " mA"}), reading});
  } else {
    out.push_back({"load", view::cat({num(f.load_percent, 0), " %"}), reading});
  }
  out.push_back({"voltage", view::cat({num(f.voltage_v, 1), " V"}), reading});
  std::string temp = view::cat({num(f.temperature_c, 1), " C"});
  if (info.robot != nullptr) {
    temp += view::cat({" (console limit ", num(info.robot->temperature_limit_c, 0), " C)"});
  }
  const bool hot =
      info.robot != nullptr && f.temperature_c >= info.robot->temperature_limit_c - 5.0;
  out.push_back({"temperature", temp, hot ? Role::Fault : reading});
  out.push_back({"hw error", dxl2::describe_hardware_error(f.hardware_error),
                 f.hardware_error != 0 ? Role::Fault : Role::Ok});
  out.push_back({"alert", f.alert ? "yes" : "no", f.alert ? Role::Fault : Role::Dim});
  out.push_back({"state",
                 view::cat({"torque ", f.torque_enabled ? "on" : "off", "  LED ",
                            f.led_on ? "on" : "off", f.moving ? "  moving" : ""}),
                 Role::Normal});
  out.push_back({"errors",
                 view::cat({view::integer(static_cast<long long>(f.timeouts)), " timeouts ",
                            view::integer(static_cast<long long>(f.crc_errors)), " crc ",
                            view::integer(static_cast<long long>(f.alerts)), " alerts"}),
                 f.timeouts + f.crc_errors + f.alerts > 0 ? Role::Warn : Role::Dim});
  if (static_cast<int>(m) == s.rebooting_module) {
    out.push_back({"", "REBOOTING", Role::Warn});
  }
  return out;
}

/// "b reboot  l LED  t torque  I read  k/j servo  i close": only keys the keymap binds.
std::string detail_keys(const ConsoleInfo& info, std::string_view sep) {
  std::string out;
  auto add = [&](std::string_view chord, std::string_view what) {
    if (chord.empty()) return;
    if (!out.empty()) out += sep;
    out += view::cat({chord, " ", what});
  };
  for (const auto& [action, what] : {std::pair{"servo.reboot", "reboot"},
                                     {"servo.led", "LED"},
                                     {"servo.torque", "torque"},
                                     {"servo.ping", "ping"},
                                     {"servo.inspect", "read table"}}) {
    // Only the bindings without an id act on the selected servo.
    for (const KeyHelp& k : info.keys) {
      if (k.action == action) {
        add(k.chord, what);
        break;
      }
    }
  }
  const std::string_view prev = view::chord_for(info, "ui.servo_prev");
  const std::string_view next = view::chord_for(info, "ui.servo_next");
  if (!prev.empty() && !next.empty()) add(view::cat({prev, "/", next}), "servo");
  add(view::chord_for(info, "ui.servo_detail"), "close");
  return out;
}

}  // namespace

void draw_servo_detail(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                       const LoopSnapshot& snapshot, const ServoHistory& history,
                       const LogBook& log, const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  const std::size_t n = snapshot.feedback.size();
  if (n == 0) {
    area.box("servo", info.ascii, Role::Title);
    view::Area(canvas, x + 2, y + 1, w - 4, h - 2).put(0, 0, "no servos", Role::Dim);
    return;
  }
  const std::size_t m = std::min(ui.servo_cursor, n - 1);
  const RobotModel* robot = info.robot;
  const long long id =
      robot != nullptr && m < robot->modules.size() ? robot->modules[m].servo_id : -1;
  std::string title = view::cat({"servo id ", id >= 0 ? view::integer(id) : std::string("?"),
                                 g.separator, "module ", view::integer(m)});
  if (robot != nullptr && m < robot->modules.size()) {
    const Axis axis =
        robot->axis_of(m, snapshot.on_side ? Orientation::OnSide : Orientation::Upright);
    title += view::cat({g.separator, axis == Axis::Vertical ? "vertical" : "lateral"});
  }
  area.box(title, info.ascii, Role::Title);
  view::Area inner(canvas, x + 2, y + 1, w - 4, h - 2);
  const int iw = inner.width(), ih = inner.height();
  if (iw <= 0 || ih <= 0) return;

  // The log lines about this servo, newest last.
  std::vector<std::size_t> mine;
  for (std::size_t k = log.size(); k-- > 0 && mine.size() < 64;) {
    const std::string& t = log.at(k).text;
    if ((id >= 0 && mentions(t, "servo id", id)) ||
        mentions(t, "module", static_cast<long long>(m))) {
      mine.push_back(k);
    }
  }
  std::reverse(mine.begin(), mine.end());

  const int keys_row = ih - 1;
  const int body = std::max(0, ih - 1);
  const std::vector<Line> lines = feedback_lines(info, snapshot, m);
  // The top part as tall as its longer side (the feedback and its sparkline, or the control
  // table in its columns); the log lines about the servo get the rest, a few at least.
  const int left_w = std::min(kFeedbackWidth, iw);
  const int right_x = left_w + 2;
  const int right_w = iw - right_x;
  const ServoDetails& d = snapshot.details;
  const bool table_here = d.module == static_cast<int>(m) && d.ok;
  const std::size_t count = table_here ? std::min(d.count, ServoDetails::kMaxValues) : 0;
  int name_w = 0, val_w = 0;
  for (std::size_t i = 0; i < count; ++i) {
    name_w = std::max(name_w, text_width(d.values[i].name));
    val_w = std::max(val_w,
                     text_width(value_text(d.values[i].value)) + 1 + text_width(d.values[i].unit));
  }
  int col_w = std::max(kValueColumnMin, name_w + 2 + val_w);
  const int cols = std::max(1, (right_w + 2) / (col_w + 2));
  // One narrow column (80 columns): the names are shortened, never the values and their units.
  if (cols == 1) col_w = std::max(val_w + 2, std::min(col_w, right_w));
  const int right_need = 1 + (static_cast<int>(count) + cols - 1) / cols;
  const int left_need = static_cast<int>(lines.size()) + 2;
  const int top_rows =
      std::clamp(std::max(left_need, right_need), 0, std::max(0, body - kHistoryMin - 1));

  // Left: the feedback, then the sparkline.
  constexpr int kLabelW = 12;
  int row = 0;
  for (const Line& l : lines) {
    if (row >= top_rows) break;
    inner.put(0, row, l.label, Role::Dim);
    inner.put(l.label.empty() ? 0 : kLabelW, row, l.value, l.role,
              left_w - (l.label.empty() ? 0 : kLabelW));
    ++row;
  }
  if (row < top_rows) {
    const int spark_w = std::max(1, left_w - kLabelW);
    const std::vector<double> v = history.recent(m, static_cast<std::size_t>(spark_w));
    double scale = 2.0;
    for (const double e : v) scale = std::max(scale, e);
    inner.put(0, row, "|err|", Role::Dim);
    const auto top = static_cast<double>(g.spark.size() - 1);
    int sx = kLabelW;
    for (const double e : v) {
      const auto k = static_cast<std::size_t>(std::clamp(std::round(e / scale * top), 0.0, top));
      inner.put_char(sx++, row, g.spark[k], e >= 5.0 ? Role::Warn : Role::Normal);
    }
    if (v.empty()) inner.put(kLabelW, row, "no samples yet", Role::Dim);
    ++row;
    if (row < top_rows) {
      inner.put(kLabelW, row,
                view::cat({"full = ", view::fixed(scale, 1), info.ascii ? " deg" : " °"}),
                Role::Dim);
    }
  }

  // Right: the control table as servo.inspect last read it, in as many columns as fit.
  if (right_w > 0 && top_rows > 0) {
    const std::string_view inspect = view::chord_for(info, "servo.inspect");
    if (d.module != static_cast<int>(m)) {
      const std::string how =
          inspect.empty() ? std::string("control table: reading...")
                          : view::cat({"control table not read: press ", inspect, " to read it"});
      const std::vector<std::string> how_lines = view::wrap(how, right_w);
      for (std::size_t i = 0; i < how_lines.size() && static_cast<int>(i) < top_rows; ++i) {
        inner.put(right_x, static_cast<int>(i), how_lines[i], Role::Dim);
      }
    } else if (!d.ok) {
      const std::string why = view::cat({"control table read failed: ", d.error.data()});
      const std::vector<std::string> w_lines = view::wrap(why, right_w);
      for (std::size_t i = 0; i < w_lines.size() && static_cast<int>(i) < top_rows; ++i) {
        inner.put(right_x, static_cast<int>(i), w_lines[i], Role::Fault);
      }
    } else {
      const double age = std::max(0.0, snapshot.t_s - d.read_at_s);
      std::string head = view::cat({"control table (read ", view::fixed(age, 1), " s ago"});
      head += inspect.empty() ? ")" : view::cat({"; ", inspect, " reads again)"});
      inner.put(right_x, 0, view::truncate(head, right_w, g.ellipsis), Role::Title);
      const auto per_col = static_cast<std::size_t>(std::max(1, top_rows - 1));
      const std::size_t capacity = per_col * static_cast<std::size_t>(cols);
      const std::size_t listed = count <= capacity ? count : capacity - 1;
      for (std::size_t i = 0; i < listed; ++i) {
        const ControlValue& v = d.values[i];
        const int cx = right_x + static_cast<int>(i / per_col) * (col_w + 2);
        const int cy = 1 + static_cast<int>(i % per_col);
        const int nw = std::max(1, std::min(name_w, col_w - val_w - 1));
        inner.put(cx, cy, view::truncate(v.name, nw, g.ellipsis), Role::Dim);
        const std::string value =
            view::cat({value_text(v.value), v.unit.empty() ? "" : " ", v.unit});
        inner.put(cx + nw + 1, cy, view::pad_left(value, val_w), Role::Normal,
                  std::max(0, right_x + right_w - cx - nw - 1));
      }
      if (listed < count) {
        const int cx = right_x + static_cast<int>(listed / per_col) * (col_w + 2);
        inner.put(cx, 1 + static_cast<int>(listed % per_col),
                  view::cat({"+", view::integer(count - listed), " more (a taller terminal)"}),
                  Role::Dim);
      }
    }
  }

  // Below: what the log says about it, the newest last.
  const int hist_y = top_rows;
  if (hist_y < keys_row) {
    inner.put(0, hist_y,
              view::cat({"log about servo id ", view::integer(id), " / module ", view::integer(m)}),
              Role::Title);
    const int room = keys_row - hist_y - 1;
    if (mine.empty() && room > 0) inner.put(0, hist_y + 1, "nothing logged", Role::Dim);
    // The newest lines that fit, each wrapped, oldest of them first under the title.
    const int text_w = std::max(1, iw - view::kLogTextColumn);
    std::size_t from = mine.size();
    int used = 0;
    while (from > 0) {
      const int rows_n = static_cast<int>(view::wrap(log.at(mine[from - 1]).text, text_w).size());
      if (used + rows_n > room) break;
      used += rows_n;
      --from;
    }
    int r = hist_y + 1;
    for (std::size_t k = from; k < mine.size(); ++k) {
      const LogEntry& e = log.at(mine[k]);
      view::put_log_head(inner, 0, r, e);
      for (const std::string& l : view::wrap(e.text, text_w)) {
        inner.put(view::kLogTextColumn, r++, l, view::log_role(e.kind));
      }
    }
    if (from > 0 && room > 0) {
      inner.put_right(hist_y, view::cat({view::integer(from), " older in the log"}), Role::Dim);
    }
  }
  inner.put(0, keys_row, view::truncate(detail_keys(info, g.separator), iw, g.ellipsis), Role::Dim);
}

}  // namespace snake
