// The overlays: the keymap help and the gait picker, drawn over the screen in a box.

#include <algorithm>
#include <string>

#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {
namespace {

constexpr int kColumnGap = 3;
constexpr int kMinDescription = 10;
constexpr int kReadableDescription = 24;  ///< most descriptions' first words
const std::string kHold = "(hold)";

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

void draw_help(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info) {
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
  int chord_w = 0, action_w = 0, desc_w = 0;
  for (const KeyHelp& k : info.keys) {
    chord_w = std::max(chord_w, text_width(k.chord));
    action_w = std::max(action_w, text_width(k.action));
    desc_w = std::max(desc_w, text_width(k.description) + (k.hold ? 1 + text_width(kHold) : 0));
  }
  chord_w = std::min(chord_w, 12);
  // As many columns as it takes to show every binding, while each can still name its action.
  int cols = 1;
  while (static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows) < n) {
    const int next_w = (iw - cols * kColumnGap) / (cols + 1);
    if (next_w < chord_w + 1 + 12) break;
    ++cols;
  }
  const int col_w = (iw - (cols - 1) * kColumnGap) / cols;
  // A newcomer reads the descriptions: the action names give way when both do not fit.
  const bool show_action = col_w - chord_w - 2 - std::min(action_w, 20) >= kReadableDescription;
  const int aw = show_action ? std::min(action_w, col_w - chord_w - 2 - kReadableDescription) : 0;
  const int dw = col_w - chord_w - 1 - (show_action ? aw + 1 : 0);
  const std::size_t capacity = static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows);
  // When even that does not fit, the last cell says how many are left out.
  const std::size_t listed = n <= capacity ? n : capacity - 1;
  const auto per_col = static_cast<std::size_t>(rows);

  for (std::size_t i = 0; i < listed; ++i) {
    const KeyHelp& k = info.keys[i];
    const int cx = static_cast<int>(i / per_col) * (col_w + kColumnGap);
    const int row = static_cast<int>(i % per_col);
    inner.put(cx, row, view::truncate(k.chord, chord_w, g.ellipsis), Role::Title);
    if (show_action) {
      inner.put(cx + chord_w + 1, row, view::truncate(k.action, aw, g.ellipsis), Role::Normal);
    }
    const int dx = cx + chord_w + 1 + (show_action ? aw + 1 : 0);
    if (dw >= kMinDescription) {
      std::string d = k.description;
      const int room = k.hold ? dw - 1 - text_width(kHold) : dw;
      d = view::truncate(d, room, g.ellipsis);
      const int written = inner.put(dx, row, d, Role::Dim);
      if (k.hold) inner.put(dx + written + (written > 0 ? 1 : 0), row, kHold, Role::Warn);
    } else if (k.hold && dw >= text_width(kHold)) {
      inner.put(dx, row, kHold, Role::Warn);
    }
  }
  if (listed < n) {
    const std::size_t i = listed;
    inner.put(static_cast<int>(i / per_col) * (col_w + kColumnGap), static_cast<int>(i % per_col),
              view::cat({g.ellipsis, " ", view::integer(n - listed), " more"}), Role::Dim);
  }
  if (hint_rows > 0) {
    const std::string_view chord = view::chord_for(info, "ui.help");
    const std::string hint =
        view::cat({chord.empty() ? std::string_view("ui.help") : chord, " closes", g.separator,
                   kHold, ": acts while held (the input lease)"});
    inner.put(0, inner.height() - 1, view::truncate(hint, iw, g.ellipsis), Role::Dim);
  }
}

void draw_gait_picker(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  area.box(view::cat({"gaits (", g.current, " in use)"}), info.ascii, Role::Title);
  view::Area inner(canvas, x + 1, y + 1, w - 2, h - 2);
  const int iw = inner.width();
  if (iw <= 0 || inner.height() <= 0) return;
  const std::size_t n = info.gaits.size();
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
  for (const GaitSpec* gait : info.gaits) {
    if (gait != nullptr) name_w = std::max(name_w, text_width(gait->name));
  }
  name_w = std::min(name_w, std::max(8, iw / 3));

  for (std::size_t r = 0; r < rows && first + r < n; ++r) {
    const std::size_t i = first + r;
    const GaitSpec* gait = info.gaits[i];
    const int row = static_cast<int>(r);
    const bool here = i == cursor;
    const Role base = here ? Role::Highlight : Role::Normal;
    if (here) {
      inner.fill(0, row, iw, 1, U' ', Role::Highlight);
      inner.put(0, row, g.cursor, Role::Highlight);
    }
    if (i == snapshot.gait) inner.put(2, row, g.current, here ? base : Role::Ok);
    const std::string name = gait != nullptr ? gait->name : std::string("?");
    inner.put(4, row, view::truncate(name, name_w, g.ellipsis), base);
    if (gait != nullptr) {
      const int dx = 4 + name_w + 2;
      inner.put(dx, row, view::truncate(gait->description, iw - dx, g.ellipsis),
                here ? base : Role::Dim);
    }
  }
  if (first > 0) area.put(w - 1, 1, g.up, Role::Dim);
  if (first + rows < n) area.put(w - 1, static_cast<int>(rows), g.down, Role::Dim);
  if (hint_rows > 0) {
    inner.put(1, inner.height() - 1, view::truncate(picker_hint(info), iw - 1, g.ellipsis),
              Role::Dim);
  }
}

}  // namespace snake
