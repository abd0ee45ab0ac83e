// The overlays: the keymap help and the gait picker, drawn over the screen in a box.

#include <algorithm>
#include <string>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

constexpr int kColumnGap = 3;
constexpr int kReadableDescription = 20;  ///< narrower descriptions go under their binding
constexpr int kChordMax = 12;
constexpr int kActionMax = 28;
const std::string kHold = "(hold)";

/// Where the help puts each binding, for a box whose inside is `iw` x `rows` (plus a hint row).
/// The fewest columns that show every binding whole; else one column that scrolls.
struct HelpLayout {
  int cols = 1;
  int chord_w = 0, action_w = 0, desc_w = 0, col_w = 0;
  bool stacked = false;  ///< descriptions under their binding, not beside it (narrow boxes)
  std::vector<std::vector<std::string>> desc;  ///< per binding, wrapped
  std::vector<int> col, row;                   ///< per binding, when nothing scrolls
  int used_rows = 0;                           ///< the tallest column
  int widest = 0;                              ///< the widest description line
  bool scroll = false;
  int lines = 0;  ///< lines in scroll mode
};

std::string described(const KeyHelp& k) {
  return k.hold ? view::cat({k.description, " ", kHold}) : k.description;
}

HelpLayout help_layout(const ConsoleInfo& info, int iw, int rows) {
  HelpLayout best;
  for (const KeyHelp& k : info.keys) {
    best.chord_w = std::max(best.chord_w, std::min(kChordMax, text_width(k.chord)));
    best.action_w = std::max(best.action_w, std::min(kActionMax, text_width(k.action)));
  }
  const std::size_t n = info.keys.size();
  for (int cols = 1; cols <= 3; ++cols) {
    HelpLayout l = best;
    l.cols = cols;
    l.col_w = (iw - (cols - 1) * kColumnGap) / cols;
    l.desc_w = l.col_w - l.chord_w - 1 - l.action_w - 1;
    if (l.desc_w < kReadableDescription) {
      if (cols > 1) break;
      l.stacked = true;
      l.desc_w = std::max(1, l.col_w - 2);
    }
    l.desc.clear();
    l.col.assign(n, 0);
    l.row.assign(n, 0);
    int c = 0, r = 0;
    bool fits = true;
    for (std::size_t i = 0; i < n; ++i) {
      l.desc.push_back(view::wrap(described(info.keys[i]), l.desc_w));
      for (const std::string& d : l.desc.back()) l.widest = std::max(l.widest, text_width(d));
      const int need = static_cast<int>(l.desc.back().size()) + (l.stacked ? 1 : 0);
      if (r + need > rows && r > 0) {
        ++c;
        r = 0;
      }
      if (c >= cols || need > rows) fits = false;
      l.col[i] = c;
      l.row[i] = r;
      r += need;
      l.used_rows = std::max(l.used_rows, r);
      l.lines += need;
    }
    if (fits) return l;
    if (cols == 1) best = l;  // the scrolling layout, should nothing fit
  }
  best.scroll = true;
  best.cols = 1;
  return best;
}

/// The help's first line in a box `h` high: scrolled, and clamped so the last page is full.
int help_top(const HelpLayout& l, int rows, std::size_t scroll) {
  if (!l.scroll) return 0;
  const int most = std::max(0, l.lines - rows);
  return static_cast<int>(std::min<std::size_t>(scroll, static_cast<std::size_t>(most)));
}

/// "up/down choose  s confirm": only keys the keymap really binds, so the hint is always true.
std::string picker_hint(const ConsoleInfo& info) {
  std::string hint;
  auto add = [&hint](const std::string& part) {
    if (!hint.empty()) hint += "  ";
    hint += part;
  };
  const std::string_view prev = view::chord_for(info, "ui.param_prev");
  const std::string_view next = view::chord_for(info, "ui.param_next");
  if (!prev.empty() && !next.empty()) add(view::cat({prev, "/", next, " choose"}));
  if (const std::string_view s = view::chord_for(info, "motion.start"); !s.empty()) {
    add(view::cat({s, " confirm"}));
  }
  if (const std::string_view p = view::chord_for(info, "ui.gait_picker"); !p.empty()) {
    add(view::cat({p, " close"}));
  }
  return hint;
}

}  // namespace

namespace view {

HelpBox help_box(const ConsoleInfo& info, int screen_w, int screen_h) {
  const int max_w = screen_w - 4, max_h = screen_h - 2;
  const HelpLayout l = help_layout(info, max_w - 4, max_h - 3);
  if (l.scroll || l.cols > 1) return {max_w, l.scroll ? max_h : l.used_rows + 3};
  const int want = 4 + l.chord_w + 1 + (l.stacked ? 0 : l.action_w + 1) + l.widest;
  return {std::clamp(want, std::min(48, max_w), max_w), std::max(l.used_rows + 3, 5)};
}

}  // namespace view

std::size_t help_max_scroll(const ConsoleInfo& info, int screen_width, int screen_height) {
  const view::HelpBox box = view::help_box(info, screen_width, screen_height);
  const int rows = box.h - 3;
  const HelpLayout l = help_layout(info, box.w - 4, rows);
  return l.scroll ? static_cast<std::size_t>(std::max(0, l.lines - rows)) : 0;
}

void draw_help(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
               const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  area.box("keys", info.ascii, Role::Title);
  view::Area inner(canvas, x + 2, y + 1, w - 4, h - 2);
  const int iw = inner.width();
  if (iw <= 0 || inner.height() <= 0) return;
  const std::size_t n = info.keys.size();
  if (n == 0) {
    inner.put(0, 0, "no keys bound", Role::Dim);
    return;
  }

  const int hint_rows = inner.height() >= 3 ? 1 : 0;
  const int rows = inner.height() - hint_rows;
  const HelpLayout l = help_layout(info, iw, rows);
  const int top = help_top(l, rows, ui.help_scroll);

  // In scroll mode the bindings follow one another down one column from line `top`.
  int line = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const KeyHelp& k = info.keys[i];
    const int cx = l.scroll ? 0 : l.col[i] * (l.col_w + kColumnGap);
    const int first = l.scroll ? line - top : l.row[i];
    const int need = static_cast<int>(l.desc[i].size()) + (l.stacked ? 1 : 0);
    line += need;
    auto put = [&](int dx, int r, std::string_view text, Role role, int max_w) {
      if (r >= 0 && r < rows) inner.put(cx + dx, r, text, role, max_w);
    };
    put(0, first, view::truncate(k.chord, l.chord_w, g.ellipsis), Role::Title, l.chord_w);
    put(l.chord_w + 1, first, view::truncate(k.action, l.action_w, g.ellipsis), Role::Normal,
        l.action_w);
    const int dx = l.stacked ? 2 : l.chord_w + 1 + l.action_w + 1;
    const int dy = l.stacked ? first + 1 : first;
    for (std::size_t d = 0; d < l.desc[i].size(); ++d) {
      const std::string& text = l.desc[i][d];
      const int r = dy + static_cast<int>(d);
      // The hold marker stands out where the wrapped text ends with it.
      const bool marked = k.hold && d + 1 == l.desc[i].size() && text.size() >= kHold.size() &&
                          text.compare(text.size() - kHold.size(), kHold.size(), kHold) == 0;
      const std::string_view plain =
          marked ? std::string_view(text).substr(0, text.size() - kHold.size()) : text;
      put(dx, r, plain, Role::Dim, l.desc_w);
      if (marked) put(dx + text_width(plain), r, kHold, Role::Warn, l.desc_w);
    }
  }
  const bool more_above = top > 0;
  const bool more_below = l.scroll && top + rows < l.lines;
  if (more_above) area.put(w - 1, 1, g.up, Role::Dim);
  if (more_below) area.put(w - 1, rows, g.down, Role::Dim);
  if (hint_rows > 0) {
    const std::string_view chord = view::chord_for(info, "ui.help");
    std::string hint = view::cat({chord.empty() ? std::string_view("ui.help") : chord, " closes"});
    if (l.scroll) {
      const std::string_view up = view::chord_for(info, "ui.scroll_up");
      const std::string_view down = view::chord_for(info, "ui.scroll_down");
      const std::string keys =
          up.empty() || down.empty() ? std::string("scroll") : view::cat({up, "/", down});
      hint += view::cat({g.separator, "lines ", view::integer(static_cast<long long>(top + 1)), "-",
                         view::integer(static_cast<long long>(std::min(top + rows, l.lines))),
                         " of ", view::integer(static_cast<long long>(l.lines)),
                         more_below ? ", more: " : ": ", keys});
    }
    hint += view::cat({g.separator, kHold, ": acts while held"});
    inner.put(0, inner.height() - 1, view::truncate(hint, iw, g.ellipsis), Role::Dim);
  }
}

void draw_gait_picker(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  const bool sequences = std::any_of(info.sources.begin(), info.sources.end(),
                                     [](const SourceInfo& s) { return s.is_sequence(); });
  area.box(view::cat({sequences ? "gaits and sequences (" : "gaits (", g.current, " in use)"}),
           info.ascii, Role::Title);
  view::Area inner(canvas, x + 1, y + 1, w - 2, h - 2);
  const int iw = inner.width();
  if (iw <= 0 || inner.height() <= 0) return;
  const std::size_t n = info.sources.size();
  const bool origins = view::mixed_origins(info);
  if (n == 0) {
    inner.put(1, 0, "no gaits loaded", Role::Dim);
    return;
  }

  const int hint_rows = inner.height() >= 3 ? 1 : 0;
  const auto rows = static_cast<std::size_t>(inner.height() - hint_rows);
  const std::size_t cursor = std::min(ui.picker_cursor, n - 1);
  std::size_t first = 0;
  if (n > rows) {
    first = cursor > rows / 2 ? cursor - rows / 2 : 0;
    first = std::min(first, n - rows);
  }
  int name_w = 0;
  for (const SourceInfo& s : info.sources) name_w = std::max(name_w, text_width(s.name));
  name_w = std::min(name_w, std::max(8, iw / 3));

  for (std::size_t r = 0; r < rows && first + r < n; ++r) {
    const std::size_t i = first + r;
    const SourceInfo& source = info.sources[i];
    const int row = static_cast<int>(r);
    const bool here = i == cursor;
    const Role base = here ? Role::Highlight : Role::Normal;
    if (here) {
      inner.fill(0, row, iw, 1, U' ', Role::Highlight);
      inner.put(0, row, g.cursor, Role::Highlight);
    }
    if (i == snapshot.gait) inner.put(2, row, g.current, here ? base : Role::Ok);
    inner.put(4, row, view::truncate(source.name, name_w, g.ellipsis), base);
    int dx = 4 + name_w + 2;
    // Sequences are marked: they run their phases and wait at gates, a gait runs on.
    if (sequences) {
      if (source.is_sequence()) inner.put(dx, row, "sequence", here ? base : Role::Title);
      dx += view::kKindWidth;
    }
    // Whose gait it is, when they are not all from one folder: the user's own stand out.
    if (origins) {
      const bool own = source.origin != "shipped" && source.origin != "source";
      inner.put(dx, row, source.origin, here ? base : own ? Role::Title : Role::Dim);
      dx += view::kOriginWidth;
    }
    inner.put(dx, row, view::truncate(source.description, iw - dx, g.ellipsis),
              here ? base : Role::Dim);
  }
  if (first > 0) area.put(w - 1, 1, g.up, Role::Dim);
  if (first + rows < n) area.put(w - 1, static_cast<int>(rows), g.down, Role::Dim);
  if (hint_rows > 0) {
    inner.put(1, inner.height() - 1, view::truncate(picker_hint(info), iw - 1, g.ellipsis),
              Role::Dim);
  }
}

}  // namespace snake
