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
  const view::HelpBox box = view::help_box(info, screen_w, screen_h);
  return centred(box.w, box.h, screen_w, screen_h);
}

Rect picker_rect(const ConsoleInfo& info, int screen_w, int screen_h) {
  int want = 40;
  for (const SourceInfo& s : info.sources) {
    const int kind = s.is_sequence() ? view::kKindWidth : 0;
    const int origin = view::mixed_origins(info) ? view::kOriginWidth : 0;
    want = std::max(want, 8 + kind + origin + text_width(s.name) + text_width(s.description));
  }
  const int n = static_cast<int>(info.sources.size());
  return centred(std::min(screen_w - 8, want), std::min(screen_h - 4, std::max(n, 1) + 3), screen_w,
                 screen_h);
}

/// On a terminal this wide, ui.world shows the world view beside the shape instead of over it:
/// each half is then at least as wide as the whole pane at 120 columns with a long gait name.
constexpr int kBothViewsWidth = 150;

/// The pane right of the gait panel: the shape, the world view (ui.world), or both side by side;
/// the strip charts (ui.plot) in place of both, or beside the one chosen on a wide terminal.
void draw_right_pane(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const ServoHistory& history, const UiState& ui,
                     int screen_w) {
  if (ui.plot.shown) {
    if (screen_w < kBothViewsWidth) {
      draw_plot_view(canvas, x, y, w, h, info, snapshot, history, ui);
      return;
    }
    // The chart gets the larger half: its time axis is what gains from the width.
    const int left_w = w * 2 / 5;
    if (ui.world_view) {
      draw_world_view(canvas, x, y, left_w, h, info, snapshot, history);
    } else {
      draw_shape_view(canvas, x, y, left_w, h, info, snapshot);
    }
    draw_plot_view(canvas, x + left_w, y, w - left_w, h, info, snapshot, history, ui);
  } else if (!ui.world_view) {
    draw_shape_view(canvas, x, y, w, h, info, snapshot);
  } else if (screen_w >= kBothViewsWidth) {
    const int shape_w = w / 2;
    draw_shape_view(canvas, x, y, shape_w, h, info, snapshot);
    draw_world_view(canvas, x + shape_w, y, w - shape_w, h, info, snapshot, history);
  } else {
    draw_world_view(canvas, x, y, w, h, info, snapshot, history);
  }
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

  draw_status_bar(canvas, 0, 0, w, info, snapshot, ui.gamepad);
  int y = 2;
  const auto banner = static_cast<int>(view::banner_lines(info, snapshot, ui, w).size());
  if (banner > 0) view::draw_banner(canvas, 0, y, w, info, snapshot, ui);
  y += banner;
  const int footer_y = h - 1;
  // A replay's time bar sits right above the footer.
  const int replay_rows = ui.replay.active ? 1 : 0;
  const int below_banner = y;
  int avail = footer_y - replay_rows - y;

  // The start-up findings take their rows first: they are what the operator must read before
  // arming, and the log pane would scroll them away.
  std::vector<std::size_t> findings;
  if (!ui.findings_acknowledged) findings = startup_findings(log_book);
  const int findings_rows =
      findings.empty() ? 0
                       : view::findings_rows(log_book, findings, w - 1,
                                             std::max(0, avail - kPanelsMin - kLogMin - kTableMin));
  avail -= findings_rows;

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
  const int gait_w = view::gait_panel_width(info, snapshot, w);
  // A sequence's status rows come before its parameters.
  const int panels_full =
      static_cast<int>(snapshot.param_count) +
      (snapshot.sequence.active ? 2 + view::sequence_status_rows(info, snapshot, gait_w - 2) : 3);
  grow(table, table_full);
  grow(log, kLogComfortable);
  grow(panels, std::max(kPanelsMin, std::min(panels_full, avail / 2)));
  grow(log, static_cast<int>(LoopSnapshot::kEvents));
  grow(table, table + extra);

  draw_gait_panel(canvas, 0, y, gait_w, panels, info, snapshot, ui);
  draw_right_pane(canvas, gait_w, y, w - gait_w, panels, info, snapshot, history, ui, w);
  y += panels;
  draw_servo_table(canvas, 0, y, w, table, info, snapshot, history, ui);
  y += table;
  if (findings_rows > 0) {
    view::draw_findings(canvas, 1, y, w - 1, findings_rows, info, log_book, findings);
    y += findings_rows;
  }
  draw_log(canvas, 1, y, w - 1, log, log_book);
  if (replay_rows > 0) draw_replay_bar(canvas, 0, footer_y - 1, w, info, ui);
  if (ui.prompt_active || !ui.notice.empty()) {
    view::draw_status_line(canvas, 0, footer_y, w, info, snapshot, ui);
  } else {
    canvas.put(1, footer_y, fit_footer(info.footer, w - 2), Role::Normal);
  }

  if (ui.overlay == Overlay::Help) {
    const Rect r = help_rect(info, w, h);
    draw_help(canvas, r.x, r.y, r.w, r.h, info, ui);
  } else if (ui.overlay == Overlay::GaitPicker) {
    const Rect r = picker_rect(info, w, h);
    draw_gait_picker(canvas, r.x, r.y, r.w, r.h, info, snapshot, ui);
  } else if (ui.overlay == Overlay::Log) {
    // Under the status bar and the banner, over everything else but the status line.
    draw_log_view(canvas, 0, below_banner, w, footer_y - below_banner, info, log_book, ui);
  } else if (ui.overlay == Overlay::ServoDetail) {
    draw_servo_detail(canvas, 0, below_banner, w, footer_y - below_banner, info, snapshot, history,
                      log_book, ui);
  } else if (ui.overlay == Overlay::Teach) {
    // The servo table stays under it: the joints being shaped, the one selected to jog.
    const int area = footer_y - below_banner;
    const int table_rows = std::min(static_cast<int>(snapshot.feedback.size()) + 2, area / 2);
    const int teach = view::teach_rows(info, ui, w, area, table_rows);
    draw_teach(canvas, 0, below_banner, w, teach, info, snapshot, ui);
    if (area - teach > 1) {
      draw_servo_table(canvas, 0, below_banner + teach, w, area - teach, info, snapshot, history,
                       ui);
    }
  } else if (ui.overlay == Overlay::InputTester) {
    draw_input_tester(canvas, 0, below_banner, w, footer_y - below_banner, info, ui);
  }
  if (info.ascii) view::to_ascii(canvas);
  return canvas;
}

}  // namespace snake
