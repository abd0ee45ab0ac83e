// The whole screen's layout: which view goes where at each terminal size.
#include "snake/view/console_view.hpp"

#include <algorithm>
#include <string>

#include "view_text.hpp"

namespace snake {
namespace {

// Rows each part gets at the minimum size (80 x 24); more rows go first to the table until every
// module has one, then to the log, then to the panels.
constexpr int kPanelsMin = 7;  ///< box, four parameters, the hint
constexpr int kLogMin = 2;
constexpr int kLogComfortable = 3;
constexpr int kTableMin = 4;
constexpr int kGaitPanelMin = 44;  ///< fits a parameter path, its value and its target
constexpr int kGaitPanelMax = 64;  ///< wider shows nothing more: the shape gets the rest

void draw_too_small(TextCanvas& canvas) {
  const int w = canvas.width(), h = canvas.height();
  if (w <= 0 || h <= 0) return;
  const std::string size = view::cat(
      {view::integer(static_cast<long long>(w)), " x ", view::integer(static_cast<long long>(h))});
  const std::string need = view::cat({"need ", view::integer(static_cast<long long>(kMinWidth)),
                                      " x ", view::integer(static_cast<long long>(kMinHeight))});
  std::vector<std::string> lines{view::cat({"terminal too small: ", size, ", ", need})};
  if (text_width(lines[0]) > w) lines = {view::cat({"terminal too small: ", size}), need};
  const int top = (h - static_cast<int>(lines.size())) / 2;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string line = view::truncate(lines[i], w, "~");
    canvas.put(std::max(0, (w - text_width(line)) / 2), std::max(0, top) + static_cast<int>(i),
               line, Role::Warn);
  }
}

/// The footer cut at a gap between two bindings, so no hint is left half-written.
std::string fit_footer(const std::string& footer, int width) {
  if (text_width(footer) <= width) return footer;
  std::size_t cut = std::string::npos;
  for (std::size_t at = footer.find("  "); at != std::string::npos;
       at = footer.find("  ", at + 1)) {
    if (text_width(std::string_view(footer).substr(0, at)) > width) break;
    cut = at;
  }
  if (cut == std::string::npos) return view::truncate(footer, width, "");
  return footer.substr(0, cut);
}

struct Rect {
  int x, y, w, h;
};

Rect centred(int w, int h, int screen_w, int screen_h) {
  return {(screen_w - w) / 2, (screen_h - h) / 2, w, h};
}

Rect help_rect(const ConsoleInfo& info, int screen_w, int screen_h) {
  int chord_w = 0, action_w = 0, desc_w = 0;
  for (const KeyHelp& k : info.keys) {
    chord_w = std::max(chord_w, std::min(12, text_width(k.chord)));
    action_w = std::max(action_w, text_width(k.action));
    desc_w = std::max(desc_w, text_width(k.description) + (k.hold ? 7 : 0));
  }
  const int one_w = 4 + chord_w + 1 + action_w + 1 + desc_w;
  const int n = static_cast<int>(info.keys.size());
  const int max_w = screen_w - 4, max_h = screen_h - 2;
  if (one_w <= max_w && n + 3 <= max_h) {
    return centred(std::max(one_w, 40), std::max(n + 3, 5), screen_w, screen_h);
  }
  return centred(std::min(max_w, 2 * one_w + 3), std::min(max_h, (n + 1) / 2 + 3), screen_w,
                 screen_h);
}

Rect picker_rect(const ConsoleInfo& info, int screen_w, int screen_h) {
  int want = 40;
  for (const GaitSpec* g : info.gaits) {
    if (g != nullptr) want = std::max(want, 8 + text_width(g->name) + text_width(g->description));
  }
  const int n = static_cast<int>(info.gaits.size());
  return centred(std::min(screen_w - 8, want), std::min(screen_h - 4, std::max(n, 1) + 3), screen_w,
                 screen_h);
}

}  // namespace

TextCanvas render_console(const ConsoleInfo& info, const LoopSnapshot& snapshot,
                          const ServoHistory& history, const LogBook& log_book, const UiState& ui,
                          int width, int height) {
  TextCanvas canvas(width, height);
  const int w = canvas.width(), h = canvas.height();
  if (w < kMinWidth || h < kMinHeight) {
    draw_too_small(canvas);
    return canvas;
  }

  draw_status_bar(canvas, 0, 0, w, info, snapshot);
  int y = 2;
  if (view::wants_banner(snapshot, ui)) view::draw_banner(canvas, 0, y++, w, info, snapshot, ui);
  const int footer_y = h - 1;
  const int avail = footer_y - y;

  int panels = kPanelsMin, log = kLogMin;
  int table = std::max(1, avail - panels - log);
  table = std::min(table, kTableMin);
  int extra = avail - panels - log - table;
  auto grow = [&extra](int& part, int up_to) {
    const int more = std::clamp(up_to - part, 0, std::max(0, extra));
    part += more;
    extra -= more;
  };
  const int table_full = static_cast<int>(snapshot.feedback.size()) + 1;
  const int panels_full = static_cast<int>(snapshot.param_count) + 3;
  grow(table, table_full);
  grow(log, kLogComfortable);
  grow(panels, std::max(kPanelsMin, std::min(panels_full, avail / 2)));
  grow(log, static_cast<int>(LoopSnapshot::kEvents));
  grow(table, table + extra);

  const int gait_w = std::clamp(w * 45 / 100, kGaitPanelMin, kGaitPanelMax);
  draw_gait_panel(canvas, 0, y, gait_w, panels, info, snapshot, ui);
  draw_shape_view(canvas, gait_w, y, w - gait_w, panels, info, snapshot);
  y += panels;
  draw_servo_table(canvas, 0, y, w, table, info, snapshot, history, ui);
  y += table;
  draw_log(canvas, 1, y, w - 1, log, log_book);
  canvas.put(1, footer_y, fit_footer(info.footer, w - 2), Role::Normal);

  if (ui.overlay == Overlay::Help) {
    const Rect r = help_rect(info, w, h);
    draw_help(canvas, r.x, r.y, r.w, r.h, info);
  } else if (ui.overlay == Overlay::GaitPicker) {
    const Rect r = picker_rect(info, w, h);
    draw_gait_picker(canvas, r.x, r.y, r.w, r.h, info, snapshot, ui);
  }
  return canvas;
}

}  // namespace snake
