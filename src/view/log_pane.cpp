// The log pane: the newest control events, oldest at the top, as the control loop wrote them.

#include <algorithm>
#include <string>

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

void draw_log(TextCanvas& canvas, int x, int y, int w, int h, const LoopSnapshot& snapshot) {
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  if (h <= 0) return;
  const auto valid = static_cast<std::size_t>(
      std::min<std::uint64_t>(snapshot.event_count, LoopSnapshot::kEvents));
  const std::size_t shown = std::min(valid, static_cast<std::size_t>(h));
  for (std::size_t k = 0; k < shown; ++k) {
    const ControlEvent& e = snapshot.events[LoopSnapshot::kEvents - shown + k];
    const int row = static_cast<int>(k);
    const Role role = role_of(e.kind);
    // Seconds since start, as the recording's t_s column, so a line is easy to find there.
    area.put(0, row, view::pad_left(view::fixed(e.t_s, 1) + "s", kTimeWidth), Role::Dim);
    area.put(kTimeWidth + 1, row, view::pad_right(event_kind_name(e.kind), kKindWidth),
             e.kind == EventKind::Info || e.kind == EventKind::Action ? Role::Dim : role);
    area.put(kTimeWidth + kKindWidth + 2, row, e.text_view(), role);
  }
}

}  // namespace snake
