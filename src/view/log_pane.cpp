// The log pane: the newest lines of the run's log, oldest at the top.

#include <algorithm>
#include <string>
#include <vector>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

constexpr int kTimeWidth = 8;  ///< "  1234.5s"
constexpr int kKindWidth = 7;  ///< "warning"

Role role_of(EventKind kind) {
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

}  // namespace

void draw_log(TextCanvas& canvas, int x, int y, int w, int h, const LogBook& log) {
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  if (h <= 0) return;
  const std::size_t valid = log.size();
  // Newest at the bottom; a long message wraps onto further lines instead of being cut.
  constexpr int kTextColumn = kTimeWidth + kKindWidth + 2;
  const int text_w = std::max(1, w - kTextColumn);
  int bottom = h;
  for (std::size_t k = 0; k < valid && bottom > 0; ++k) {
    const LogEntry& e = log.at(valid - 1 - k);
    const std::vector<std::string> lines = view::wrap(e.text, text_w);
    const int top = bottom - static_cast<int>(lines.size());
    const Role role = role_of(e.kind);
    for (std::size_t l = 0; l < lines.size(); ++l) {
      const int row = top + static_cast<int>(l);
      if (row >= 0) area.put(kTextColumn, row, lines[l], role);
    }
    if (top >= 0) {
      // Seconds since start, as the recording's t_s column, so a line is easy to find there.
      area.put(0, top, view::pad_left(view::fixed(e.t_s, 1) + "s", kTimeWidth), Role::Dim);
      area.put(kTimeWidth + 1, top, view::pad_right(event_kind_name(e.kind), kKindWidth),
               e.kind == EventKind::Info || e.kind == EventKind::Action ? Role::Dim : role);
    }
    bottom = top;
  }
}

}  // namespace snake
