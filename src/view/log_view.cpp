// The full-screen log (scrollback of the whole run, filters, wrapped lines) and the pinned
// start-up findings.

#include <algorithm>
#include <string>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {

bool log_filter_accepts(LogFilter filter, EventKind kind) {
  switch (filter) {
    case LogFilter::All:
      return true;
    case LogFilter::Faults:
      return kind == EventKind::Fault;
    case LogFilter::Warnings:
      // Everything that went wrong: a fault is worse than a warning, never hidden by this one.
      return kind == EventKind::Warning || kind == EventKind::Fault;
    case LogFilter::Actions:
      return kind == EventKind::Action;
    case LogFilter::Marks:
      return kind == EventKind::Mark;
  }
  return true;
}

const char* log_filter_name(LogFilter filter) {
  switch (filter) {
    case LogFilter::All:
      return "all";
    case LogFilter::Faults:
      return "faults";
    case LogFilter::Warnings:
      return "warnings+faults";
    case LogFilter::Actions:
      return "actions";
    case LogFilter::Marks:
      return "marks";
  }
  return "?";
}

namespace {

using view::kLogTextColumn;

constexpr int kFindingsMaxRows = 6;

/// The message column's width in a log view `box_w` wide: borders, a margin each side, the time
/// and the kind.
int message_width(int box_w) {
  return std::max(1, box_w - 4 - kLogTextColumn);
}

std::size_t lines_of(const LogEntry& e, int text_w) {
  // Most lines fit: counting them needs no wrapping.
  if (text_width(e.text) <= text_w) return 1;
  return view::wrap(e.text, text_w).size();
}

std::size_t count_lines(const LogBook& log, LogFilter filter, int text_w) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogEntry& e = log.at(i);
    if (log_filter_accepts(filter, e.kind)) n += lines_of(e, text_w);
  }
  return n;
}

/// "L/esc close", "pgup/pgdn up/down scroll": the keys the console's log view answers to.
std::string log_keys(const ConsoleInfo& info, std::string_view sep) {
  const std::string_view up = view::chord_for(info, "ui.scroll_up");
  const std::string_view down = view::chord_for(info, "ui.scroll_down");
  const std::string_view log = view::chord_for(info, "ui.log");
  std::string scroll = up.empty() || down.empty() ? std::string() : view::cat({up, "/", down, " "});
  return view::cat(
      {scroll, "up/down scroll", sep, "f filter", sep, log, log.empty() ? "" : "/", "esc close"});
}

}  // namespace

std::size_t log_view_lines(const LogBook& log, LogFilter filter, int screen_width) {
  return count_lines(log, filter, message_width(screen_width));
}

std::size_t log_view_page(int screen_height) {
  // Rows under the status bar and the tallest banner, over the status line, in the box (two
  // borders and the keys' row).
  const int rows = screen_height - 2 - static_cast<int>(view::kBannerMaxRows) - 1 - 3;
  return static_cast<std::size_t>(std::max(1, rows));
}

std::size_t log_view_max_scroll(const LogBook& log, LogFilter filter, int screen_width,
                                int screen_height) {
  const std::size_t total = log_view_lines(log, filter, screen_width);
  const std::size_t page = log_view_page(screen_height);
  return total > page ? total - page : 0;
}

void draw_log_view(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                   const LogBook& log, const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  const int text_w = message_width(w);
  const std::size_t total = count_lines(log, ui.log_filter, text_w);
  view::Area inner(canvas, x + 2, y + 1, w - 4, h - 2);
  const int rows = inner.height() - 1;  // the last row names the keys
  const auto page = static_cast<std::size_t>(std::max(0, rows));
  const std::size_t max_scroll = total > page ? total - page : 0;
  const std::size_t scroll = std::min(ui.log_scroll, max_scroll);
  // Display lines counted from the oldest: [top, bottom) is on screen.
  const std::size_t bottom = total - scroll;
  const std::size_t top = bottom > page ? bottom - page : 0;

  std::string where = total == 0 ? std::string("no lines")
                                 : view::cat({"lines ", view::integer(top + 1), "-",
                                              view::integer(bottom), " of ", view::integer(total)});
  if (scroll == 0 && total > 0) where += " (newest)";
  std::string title =
      view::cat({"log", g.separator, log_filter_name(ui.log_filter), g.separator, where});
  if (log.dropped() > 0) {
    title += view::cat({g.separator, view::integer(static_cast<std::size_t>(log.dropped())),
                        " oldest dropped (the recording has them)"});
  }
  area.box(title, info.ascii, Role::Title);
  if (rows <= 0 || inner.width() <= 0) return;

  // From the newest back, drawing the entries whose lines overlap [top, bottom).
  std::size_t end = total;  // one past the current entry's last display line
  for (std::size_t k = log.size(); k-- > 0 && end > top;) {
    const LogEntry& e = log.at(k);
    if (!log_filter_accepts(ui.log_filter, e.kind)) continue;
    const std::size_t n = lines_of(e, text_w);
    const std::size_t first = end - n;
    if (first < bottom) {
      const std::vector<std::string> lines =
          n == 1 ? std::vector<std::string>{e.text} : view::wrap(e.text, text_w);
      const Role role = view::log_role(e.kind);
      for (std::size_t l = 0; l < lines.size(); ++l) {
        const std::size_t at = first + l;
        if (at < top || at >= bottom) continue;
        inner.put(kLogTextColumn, static_cast<int>(at - top), lines[l], role);
      }
      if (first >= top) view::put_log_head(inner, 0, static_cast<int>(first - top), e);
    }
    end = first;
  }
  if (top > 0) area.put(w - 1, 1, g.up, Role::Dim);
  if (scroll > 0) area.put(w - 1, rows, g.down, Role::Dim);
  inner.put(0, rows, view::truncate(log_keys(info, g.separator), inner.width(), g.ellipsis),
            Role::Dim);
}

std::vector<std::size_t> startup_findings(const LogBook& log) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const LogEntry& e = log.at(i);
    if (e.tick != 0) break;  // in order: the first tick ends the start-up
    if (e.kind == EventKind::Warning || e.kind == EventKind::Fault) out.push_back(i);
  }
  return out;
}

namespace view {

int findings_rows(const LogBook& log, const std::vector<std::size_t>& findings, int w, int spare) {
  std::size_t lines = 1;
  for (const std::size_t i : findings) lines += wrap(log.at(i).text, std::max(1, w - 3)).size();
  const int most = std::clamp(2 + spare, 2, kFindingsMaxRows);
  return std::clamp(static_cast<int>(lines), 2, most);
}

void draw_findings(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                   const LogBook& log, const std::vector<std::size_t>& findings) {
  const Glyphs& g = glyphs(info.ascii);
  Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  if (h <= 0) return;
  const std::string_view chord = chord_for(info, "ui.log");
  const std::string ack = chord.empty() ? std::string("open the log (ui.log) to acknowledge")
                                        : cat({chord, " opens the log to acknowledge"});
  const std::string count = integer(findings.size());
  area.put(0, 0, truncate(cat({"start-up findings (", count, "): ", ack}), w, g.ellipsis),
           Role::Title);
  int row = 1;
  std::size_t shown = 0;
  for (const std::size_t i : findings) {
    const LogEntry& e = log.at(i);
    const std::vector<std::string> lines = wrap(e.text, std::max(1, w - 3));
    // The last row says how many more there are when the rest does not fit.
    const bool last_fits = row + static_cast<int>(lines.size()) <= h;
    const bool room_for_more =
        shown + 1 == findings.size() || row + static_cast<int>(lines.size()) < h;
    if (!last_fits || !room_for_more) break;
    for (std::size_t l = 0; l < lines.size(); ++l) {
      area.put(l == 0 ? 1 : 3, row++, lines[l], log_role(e.kind));
    }
    ++shown;
  }
  if (shown < findings.size() && row < h) {
    area.put(1, row, cat({"+", integer(findings.size() - shown), " more in the log"}), Role::Warn);
  }
}

}  // namespace view

}  // namespace snake
