// The gait panel: the selected gait's live parameters, where each is and where it is ramping to.

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

/// The shortest text that reads back as `v` ("60", "0.05", "1e+09"): range ends as written.
std::string compact(double v) {
  std::array<char, 32> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v == 0.0 ? 0.0 : v);
  return r.ec == std::errc{} ? std::string(buf.data(), r.ptr) : std::string("?");
}

/// Enough decimals to show one step: 1 for steps of 0.1 and up, 2 for 0.05, ...
int decimals_for(double step) {
  if (!(step > 0.0) || step >= 0.1) return 1;
  return std::min(4, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

std::string range_text(const ParamRange& r) {
  return view::cat({"[", compact(r.min), ", ", compact(r.max), "]"});
}

/// A path with its axis names shortened, then fitted to `width` cells.
std::string fit_path(const std::string& path, int width, bool abbreviate,
                     std::string_view ellipsis) {
  if (!abbreviate) return view::truncate(path, width, ellipsis);
  std::string s = path;
  for (const auto& [from, to] : {std::pair{"vertical.", "vert."}, std::pair{"lateral.", "lat."}}) {
    if (const auto at = s.find(from); at != std::string::npos) s.replace(at, std::strlen(from), to);
  }
  return view::truncate(s, width, ellipsis);
}

/// The panel's columns over every parameter of the selected gait, not just the visible ones, so
/// scrolling never shifts them.
struct Columns {
  std::vector<std::string> values, targets;
  int vw = 4, path_need = 0, rw = 0, arrow_w = 0;
  int fixed_w() const { return 2 + 1 + vw + arrow_w + vw; }  ///< cursor, gap, value → target
  /// The inner width that shows every path in full with its range.
  int full_w() const { return fixed_w() + path_need + 2 + rw; }
};

Columns columns_of(const ConsoleInfo& info, const LoopSnapshot& snapshot, const view::Glyphs& g) {
  Columns c;
  c.arrow_w = text_width(g.arrow) + 2;  // " → "
  const SourceInfo* source = view::selected_source(info, snapshot);
  if (source == nullptr) return c;
  const auto& paths = source->param_paths;
  const auto& ranges = source->param_ranges;
  const std::size_t count = std::min({snapshot.param_count, paths.size(),
                                      snapshot.param_value.size(), snapshot.param_target.size()});
  c.values.resize(count);
  c.targets.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const ParamRange r = i < ranges.size() ? ranges[i] : ParamRange{};
    const int d = decimals_for(r.step);
    c.values[i] = view::fixed(snapshot.param_value[i], d);
    c.targets[i] = view::fixed(snapshot.param_target[i], d);
    c.vw = std::max({c.vw, text_width(c.values[i]), text_width(c.targets[i])});
    c.path_need = std::max(c.path_need, text_width(paths[i]));
    c.rw = std::max(c.rw, text_width(range_text(r)));
  }
  return c;
}

constexpr int kGaitPanelMin = 44;   ///< fits a parameter path, its value and its target
constexpr int kGaitPanelWide = 64;  ///< what it had before it sized itself to its paths
constexpr int kShapeMin = 36;       ///< the shape view keeps at least this much

}  // namespace

int view::gait_panel_width(const ConsoleInfo& info, const LoopSnapshot& snapshot, int screen_w) {
  const int usual = std::clamp(screen_w * 45 / 100, kGaitPanelMin, kGaitPanelWide);
  const int need = columns_of(info, snapshot, view::glyphs(info.ascii)).full_w() + 2;
  const int most = std::max(kGaitPanelMin, std::min(screen_w - kShapeMin, screen_w * 55 / 100));
  return std::clamp(std::max(usual, need), kGaitPanelMin, std::max(usual, most));
}

void draw_gait_panel(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                     const LoopSnapshot& snapshot, const UiState& ui) {
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  const SourceInfo* source = view::selected_source(info, snapshot);
  if (snapshot.sequence.active) {
    std::string title = view::cat({"SEQUENCE ", source != nullptr ? source->name : "?"});
    if (snapshot.blending) title += " (blending)";
    area.box(title, info.ascii, Role::Title);
    const int used = view::draw_sequence_status(canvas, x + 1, y + 1, w - 2, h - 2, info, snapshot);
    if (h - 2 - used > 0) {
      view::draw_param_rows(canvas, x, y, w, h, 1 + used, info, snapshot, ui, false);
    }
    return;
  }
  std::string title = view::cat({"gait: ", source != nullptr ? source->name : "none"});
  if (snapshot.blending) title += " (blending)";
  area.box(title, info.ascii);
  view::draw_param_rows(canvas, x, y, w, h, 1, info, snapshot, ui, true);
}

void view::draw_param_rows(TextCanvas& canvas, int x, int y, int w, int h, int top,
                           const ConsoleInfo& info, const LoopSnapshot& snapshot, const UiState& ui,
                           bool with_hint) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  view::Area inner(canvas, x + 1, y + top, w - 2, h - 1 - top);
  if (inner.width() <= 0 || inner.height() <= 0) return;
  const SourceInfo* source = view::selected_source(info, snapshot);

  static const SourceInfo kNone;
  const auto& paths = (source != nullptr ? *source : kNone).param_paths;
  const auto& ranges = (source != nullptr ? *source : kNone).param_ranges;
  const std::size_t count = std::min({snapshot.param_count, paths.size(),
                                      snapshot.param_value.size(), snapshot.param_target.size()});
  if (count == 0) {
    if (with_hint) inner.put(1, 0, "no tunable parameters", Role::Dim);
    return;
  }

  auto range_of = [&](std::size_t i) { return i < ranges.size() ? ranges[i] : ParamRange{}; };
  const Columns cols = columns_of(info, snapshot, g);
  const std::vector<std::string>& values = cols.values;
  const std::vector<std::string>& targets = cols.targets;
  const int vw = cols.vw, path_need = cols.path_need, rw = cols.rw, arrow_w = cols.arrow_w;
  std::vector<bool> ramping(count);
  // A difference too small to show is not a ramp the operator needs to see.
  for (std::size_t i = 0; i < count; ++i) ramping[i] = values[i] != targets[i];
  const int fixed_w = cols.fixed_w();
  const int iw = inner.width();
  bool show_range = true;
  int path_w = path_need;
  if (iw < fixed_w + path_need + 2 + rw) {
    path_w = iw - fixed_w - 2 - rw;
    if (path_w < std::min(path_need, 18)) {
      show_range = false;
      path_w = std::min(path_need, iw - fixed_w);
    }
  }
  path_w = std::max(path_w, 1);

  const int hint_rows = with_hint && inner.height() >= 2 ? 1 : 0;
  const auto rows = static_cast<std::size_t>(inner.height() - hint_rows);
  const std::size_t cursor = std::min(ui.param_cursor, count - 1);
  // The cursor sits mid-panel where it can, so the rows on both sides of it stay in view.
  std::size_t first = 0;
  if (count > rows) {
    first = cursor > rows / 2 ? cursor - rows / 2 : 0;
    first = std::min(first, count - rows);
  }

  for (std::size_t r = 0; r < rows && first + r < count; ++r) {
    const std::size_t i = first + r;
    const int row = static_cast<int>(r);
    const bool here = i == cursor;
    const Role base = here ? Role::Highlight : Role::Normal;
    if (here) inner.fill(0, row, iw, 1, U' ', Role::Highlight);
    if (here) inner.put(0, row, g.cursor, Role::Highlight);
    int col = 2;
    // Either every path is abbreviated or none: mixed forms would read as different names.
    const std::string path = fit_path(paths[i], path_w, path_w < path_need, g.ellipsis);
    inner.put(col, row, view::pad_right(path, path_w), base);
    col += path_w + 1;
    inner.put(col, row, view::pad_left(values[i], vw), base);
    col += vw;
    if (ramping[i]) {
      const Role to = here ? Role::Highlight : Role::Warn;
      inner.put(col, row, view::cat({" ", g.arrow, " ", targets[i]}), to);
    }
    col += arrow_w + vw;
    if (show_range) inner.put(col + 2, row, range_text(range_of(i)), here ? base : Role::Dim);
  }

  // Scroll marks on the right border say there is more above or below.
  if (first > 0) area.put(w - 1, top, g.up, Role::Dim);
  if (first + rows < count) {
    area.put(w - 1, top - 1 + static_cast<int>(rows), g.down, Role::Dim);
  }

  if (hint_rows > 0) {
    const ParamRange r = range_of(cursor);
    std::string hint = view::cat({"range ", range_text(r), "  step ", compact(r.step)});
    const std::string_view up = view::chord_for(info, "ui.param_increase");
    const std::string_view down = view::chord_for(info, "ui.param_decrease");
    if (!up.empty() && !down.empty()) {
      hint += view::cat({"  ", up, "/", down, " adjust"});
    }
    inner.put(1, inner.height() - 1, view::truncate(hint, iw - 1, g.ellipsis), Role::Dim);
  }
}

}  // namespace snake
