// The log pane: the newest lines of the run's log, oldest at the top.

#include <algorithm>
#include <string>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {

using view::kLogKindWidth;
using view::kLogTimeWidth;

Role view::log_role(EventKind kind) {
  switch (kind) {
    case EventKind::Fault:
      return Role::Fault;
    case EventKind::Warning:
      return Role::Warn;
    case EventKind::Mark:
      return Role::Highlight;
    case EventKind::Info:
    case EventKind::Action:
      return Role::Normal;
  }
  return Role::Normal;
}

void view::put_log_head(Area& area, int col, int row, const LogEntry& e) {
  // Seconds since start, as the recording's t_s column, so a line is easy to find there.
  area.put(col, row, pad_left(fixed(e.t_s, 1) + "s", kLogTimeWidth), Role::Dim);
  area.put(col + kLogTimeWidth + 1, row, pad_right(event_kind_name(e.kind), kLogKindWidth),
           e.kind == EventKind::Info || e.kind == EventKind::Action ? Role::Dim : log_role(e.kind));
}

void draw_log(TextCanvas& canvas, int x, int y, int w, int h, const LogBook& log) {
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  if (h <= 0) return;
  const std::size_t valid = log.size();
  // Newest at the bottom; a long message wraps onto further lines instead of being cut.
  constexpr int kTextColumn = view::kLogTextColumn;
  const int text_w = std::max(1, w - kTextColumn);
  int bottom = h;
  for (std::size_t k = 0; k < valid && bottom > 0; ++k) {
    const LogEntry& e = log.at(valid - 1 - k);
    const std::vector<std::string> lines = view::wrap(e.text, text_w);
    const int top = bottom - static_cast<int>(lines.size());
    const Role role = view::log_role(e.kind);
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const int row = top + static_cast<int>(l);
      if (row >= 0) area.put(kTextColumn, row, lines[l], role);
    }
    if (top >= 0) {
      view::put_log_head(area, 0, top, e);
    }
    bottom = top;
  }
}

}  // namespace snake
