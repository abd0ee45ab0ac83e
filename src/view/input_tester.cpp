// The input tester: every connected gamepad's axes and buttons, live, with what each does now.

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pad_inputs.hpp"
#include "snake/view/console_view.hpp"
#include "view_text.hpp"

namespace snake {

namespace {

using view::axes_of;
using view::axis_binding;
using view::axis_text;
using view::button_binding;
using view::buttons_of;
using view::deadzone_of;
using view::Input;
using view::power_role;
using view::power_text;
using view::pressed;
using view::signed_value;

constexpr int kNameW = 13;      ///< "rightshoulder", the longest SDL name
constexpr int kValueW = 5;      ///< "+0.42"
constexpr int kActionMin = 16;  ///< a button's action column at least
constexpr int kBlockMin = 72;   ///< a pad's block beside another's only this wide
constexpr int kColumnGap = 3;
constexpr int kCellGap = 2;
constexpr std::string_view kNotBound = "not bound:";

/// The tester's own drawing: bars and lamps, in Unicode or ASCII.
struct PadGlyphs {
  char32_t fill;       ///< the axis's travel outside the deadzone
  char32_t dead_fill;  ///< the travel inside it: ignored
  char32_t dead;       ///< the deadzone, not reached
  char32_t empty;
  char32_t centre;
  std::string_view lit, unlit;  ///< a button pressed / released
};
const PadGlyphs kUnicodeGlyphs{U'█', U'▓', U'░', U'·', U'│', "●", "·"};
const PadGlyphs kAsciiGlyphs{U'#', U'=', U':', U'.', U'|', "*", "."};

/// What one pad shows: the layer its inputs mean now, and whether it leads.
struct PadView {
  const PadState* pad;
  PadLayer layer;
  bool active;
};

/// A text and how to draw it.
struct Said {
  std::string text;
  Role role = Role::Normal;
};

/// The deadman's or the modifier's mark on `in`, if it is one.
std::optional<Said> special(const ConsoleInfo& info, const GamepadStatus& status, const PadView& v,
                            const PadInput& in) {
  const GamepadMapping& m = info.gamepad;
  if (m.deadman && *m.deadman == in) {
    // The leading pad's deadman is what the mapper counts (a held button after a reconnect is
    // not, until pressed afresh); another pad's is its button.
    if (v.active) {
      return status.deadman_held ? Said{"DEADMAN held", Role::Ok} : Said{"DEADMAN up", Role::Warn};
    }
    return pressed(*v.pad, in) ? Said{"DEADMAN pressed", Role::Normal}
                               : Said{"DEADMAN up", Role::Normal};
  }
  if (m.modifier && *m.modifier == in) {
    return v.layer == PadLayer::Modifier ? Said{"MODIFIER held: layer 2", Role::Highlight}
                                         : Said{"MODIFIER up: layer 1", Role::Normal};
  }
  return std::nullopt;
}

Said button_action(const ConsoleInfo& info, const GamepadStatus& status, const PadView& v,
                   const PadInput& in) {
  if (auto s = special(info, status, v, in)) return *s;
  const PadButtonBinding* b = button_binding(info.gamepad, in, v.layer);
  if (b == nullptr) return {"-", Role::Dim};
  return {b->action_text, b->command.action == ActionId::MotionEstop ? Role::Fault : Role::Normal};
}

Said axis_action(const ConsoleInfo& info, const GamepadStatus& status, const PadView& v,
                 const PadInput& in) {
  if (auto s = special(info, status, v, in)) return *s;
  if (const PadAxisBinding* b = axis_binding(info.gamepad, in, v.layer)) return {axis_text(*b)};
  // An axis may also act as a button (a trigger bound to an action).
  if (const PadButtonBinding* b = button_binding(info.gamepad, in, v.layer)) {
    return {b->action_text,
            b->command.action == ActionId::MotionEstop ? Role::Fault : Role::Normal};
  }
  return {"-", Role::Dim};
}

bool bound(const ConsoleInfo& info, const PadView& v, const PadInput& in) {
  const GamepadMapping& m = info.gamepad;
  return (m.deadman && *m.deadman == in) || (m.modifier && *m.modifier == in) ||
         button_binding(m, in, v.layer) != nullptr;
}

/// Whether the operator is handling `p` now: a button down or an axis out of its deadzone.
bool touched(const ConsoleInfo& info, const PadView& v) {
  for (const Input& b : buttons_of(*v.pad)) {
    if (b.pressed) return true;
  }
  for (const Input& a : axes_of(*v.pad)) {
    if (std::abs(a.value) > deadzone_of(info.gamepad, a.input, v.layer)) return true;
  }
  return false;
}

/// An axis as a bar `w` cells wide: sticks from the centre, triggers from the left; the
/// deadzone's cells shaded, the travel filled (in the deadzone's shade while inside it).
void draw_bar(view::Area& area, int col, int row, int w, const Input& a, double deadzone,
              const PadGlyphs& pg) {
  if (w <= 0) return;
  const double v = std::isfinite(a.value) ? std::clamp(a.value, a.trigger ? 0.0 : -1.0, 1.0) : 0.0;
  const bool outside = std::abs(v) > deadzone;
  const int centre = a.trigger ? -1 : w / 2;
  const double lo = a.trigger ? 0.0 : -1.0;
  const auto cell_value = [&](int i) {
    return lo + (1.0 - lo) * (static_cast<double>(i) + 0.5) / static_cast<double>(w);
  };
  const int at = std::clamp(static_cast<int>(std::floor((v - lo) / (1.0 - lo) * w)), 0, w - 1);
  for (int i = 0; i < w; ++i) {
    const bool dead = std::abs(cell_value(i)) <= deadzone;
    const bool filled = a.trigger ? (v > 0.0 && i <= at)
                                  : (i != centre && ((v > 0.0 && i > centre && i <= at) ||
                                                     (v < 0.0 && i < centre && i >= at)));
    char32_t ch = dead ? pg.dead : pg.empty;
    Role role = Role::Dim;
    if (i == centre) ch = pg.centre;
    if (filled) {
      ch = dead ? pg.dead_fill : pg.fill;
      role = outside ? Role::Ok : Role::Dim;
    }
    area.put_char(col + i, row, ch, role);
  }
}

/// The rows of one pad's block, in one of three densities: 0 every button in the grid and the
/// GUID on its own row; 1 the unbound buttons listed compactly; 2 the GUID in the header too.
struct Block {
  const ConsoleInfo& info;
  const GamepadStatus& status;
  PadView v;
  int w;
  int density;

  std::vector<Input> axes() const { return axes_of(*v.pad); }
  std::vector<Input> buttons() const { return buttons_of(*v.pad); }

  std::vector<Said> header_parts() const {
    const PadState& p = *v.pad;
    std::vector<Said> parts{
        {p.name.empty() ? std::string("(no name)") : p.name, Role::Title},
        {view::cat({"id ", view::integer(static_cast<long long>(p.instance_id))}), Role::Normal},
        {p.mapped ? "mapped" : "raw: SDL has no mapping", p.mapped ? Role::Ok : Role::Warn},
        {power_text(p.power), power_role(p.power)}};
    if (v.active) parts.push_back({"LEADS", Role::Inverse});
    return parts;
  }
  int header_width() const {
    int n = 0;
    for (const Said& s : header_parts()) n += text_width(s.text) + 2;
    return n - 2;
  }
  bool guid_beside() const {
    return header_width() + 2 + 5 + text_width(v.pad->guid) <= w || density >= 2;
  }
  /// The buttons in the grid, and those listed compactly under it.
  void split(std::vector<Input>& grid, std::vector<Input>& rest) const {
    for (Input& b : buttons()) {
      if (density == 0 || bound(info, v, b.input)) {
        grid.push_back(std::move(b));
      } else {
        rest.push_back(std::move(b));
      }
    }
  }
  int cell_w(const std::vector<Input>& grid, int& cols) const {
    int action_w = kActionMin;
    for (const Input& b : grid) {
      action_w = std::max(action_w, text_width(button_action(info, status, v, b.input).text));
    }
    const int want = 2 + kNameW + 1 + std::min(action_w, 32);
    const int least = 2 + kNameW + 1 + kActionMin;
    cols = std::max(1, (w + kCellGap) / (std::min(want, w) + kCellGap));
    if (cols > 1 && (w - (cols - 1) * kCellGap) / cols < least) --cols;
    return std::max(1, (w - (cols - 1) * kCellGap) / cols);
  }
  /// Where each unbound button's name goes under the grid ("not bound:  guide  misc1 ..."),
  /// as (col, row) from the list's first row; the rows it takes in `rows`.
  std::vector<std::pair<int, int>> rest_places(const std::vector<Input>& rest, int& rows) const {
    std::vector<std::pair<int, int>> out;
    int col = text_width(kNotBound), row = 0;
    for (const Input& b : rest) {
      const int bw = text_width(b.name);
      if (col + 2 + bw > w && col > 0) {
        col = 0;
        row += 1;
        out.emplace_back(col, row);
        col = bw;
        continue;
      }
      out.emplace_back(col + 2, row);
      col += 2 + bw;
    }
    rows = rest.empty() ? 0 : row + 1;
    return out;
  }
  int height() const {
    std::vector<Input> grid, rest;
    split(grid, rest);
    int cols = 1;
    cell_w(grid, cols);
    const int grid_rows = (static_cast<int>(grid.size()) + cols - 1) / cols;
    int rest_rows = 0;
    rest_places(rest, rest_rows);
    return 1 + (guid_beside() ? 0 : 1) + static_cast<int>(axes().size()) + grid_rows + rest_rows;
  }

  void draw(view::Area& area, const PadGlyphs& pg, const view::Glyphs& g) const {
    int row = 0;
    // The header: name, id, mapping, power, whether it leads (and the GUID where it fits).
    int col = 0;
    const std::vector<Said> parts = header_parts();
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const int room = w - col;
      if (room <= 0) break;
      // The name gives way so that the facts after it stay.
      const int rest_w = header_width() - text_width(parts[0].text);
      const std::string text =
          i == 0 ? view::truncate(parts[0].text, std::max(8, w - rest_w - 2), g.ellipsis)
                 : parts[i].text;
      col += area.put(col, row, text, parts[i].role, room) + 2;
    }
    if (guid_beside()) {
      if (col + 5 < w) {
        area.put(col, row, "GUID", Role::Dim);
        area.put(col + 5, row, view::truncate(v.pad->guid, w - col - 5, g.ellipsis), Role::Dim);
      }
      ++row;
    } else {
      ++row;
      area.put(0, row, "GUID", Role::Dim);
      area.put(5, row, v.pad->guid, Role::Dim, w - 5);
      ++row;
    }

    // The axes: name, bar with the deadzone, value, what it drives.
    const int action_room = std::max(0, w - kNameW - 1 - 2 - 1 - kValueW - 2);
    // The bar takes what the longest description leaves.
    int said_w = 0;
    for (const Input& a : axes()) {
      said_w = std::max(said_w, text_width(axis_action(info, status, v, a.input).text));
    }
    int bar_w = std::clamp(action_room - said_w, 9, 41);
    if (bar_w % 2 == 0) --bar_w;  // a centre cell for a stick's rest
    for (const Input& a : axes()) {
      const double dz = deadzone_of(info.gamepad, a.input, v.layer);
      area.put(0, row, a.name, Role::Normal, kNameW);
      int c = kNameW + 1;
      area.put(c, row, "[", Role::Dim);
      draw_bar(area, c + 1, row, bar_w, a, dz, pg);
      area.put(c + 1 + bar_w, row, "]", Role::Dim);
      c += bar_w + 3;
      const bool outside = std::abs(a.value) > dz;
      area.put(c, row, view::pad_left(signed_value(a.value), kValueW),
               outside ? Role::Normal : Role::Dim);
      c += kValueW + 2;
      const Said s = axis_action(info, status, v, a.input);
      area.put(c, row, view::truncate(s.text, std::max(0, w - c), g.ellipsis), s.role);
      ++row;
    }

    // The buttons: lit while pressed, each with its action in this layer.
    std::vector<Input> grid, rest;
    split(grid, rest);
    int cols = 1;
    const int cw = cell_w(grid, cols);
    const int grid_rows = (static_cast<int>(grid.size()) + cols - 1) / cols;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const Input& b = grid[i];
      const int r = row + static_cast<int>(i) % std::max(1, grid_rows);
      const int c = static_cast<int>(i) / std::max(1, grid_rows) * (cw + kCellGap);
      area.put(c, r, b.pressed ? pg.lit : pg.unlit, b.pressed ? Role::Ok : Role::Dim);
      area.put(c + 2, r, b.name, b.pressed ? Role::Inverse : Role::Normal, kNameW);
      const Said s = button_action(info, status, v, b.input);
      const int aw = std::max(0, cw - 2 - kNameW - 1);
      area.put(c + 2 + kNameW + 1, r, view::truncate(s.text, aw, g.ellipsis), s.role);
    }
    row += grid_rows;
    if (!rest.empty()) {
      // Listed by name, each lit while pressed, so that every button can still be checked.
      int rest_rows = 0;
      const std::vector<std::pair<int, int>> at = rest_places(rest, rest_rows);
      area.put(0, row, kNotBound, Role::Dim);
      for (std::size_t i = 0; i < rest.size(); ++i) {
        area.put(at[i].first, row + at[i].second, rest[i].name,
                 rest[i].pressed ? Role::Inverse : Role::Dim);
      }
    }
  }
};

/// One row for a pad that is not shown in full.
void draw_summary(view::Area& area, int row, const PadView& v, const view::Glyphs& g) {
  const PadState& p = *v.pad;
  const int w = area.width();
  const std::string facts =
      view::cat({"  id ", view::integer(static_cast<long long>(p.instance_id)), "  ",
                 p.mapped ? "mapped" : "raw", "  ", power_text(p.power), v.active ? "  LEADS" : "",
                 "  (touch it to show it here)"});
  const std::string name = view::truncate(p.name.empty() ? std::string("(no name)") : p.name,
                                          std::max(8, w - text_width(facts)), g.ellipsis);
  const int n = area.put(0, row, name, Role::Title);
  area.put(n, row, view::truncate(facts, std::max(0, w - n), g.ellipsis), Role::Dim);
}

std::string tester_hint(const ConsoleInfo& info, const PadGlyphs& pg, std::string_view sep) {
  const std::string_view chord = view::chord_for(info, "ui.input_tester");
  std::string dead, fill;
  view::append_utf8(dead, pg.dead);
  view::append_utf8(fill, pg.fill);
  return view::cat({chord.empty() ? std::string_view("esc") : chord, " closes", sep, dead,
                    " deadzone (ignored) ", fill, " beyond it", sep, "other keys act as usual"});
}

}  // namespace

void draw_input_tester(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                       const UiState& ui) {
  const view::Glyphs& g = view::glyphs(info.ascii);
  const PadGlyphs& pg = info.ascii ? kAsciiGlyphs : kUnicodeGlyphs;
  const GamepadStatus& status = ui.gamepad;
  view::Area area(canvas, x, y, w, h);
  area.fill(0, 0, w, h);
  std::string title = "input tester";
  if (status.enabled && !status.pads.empty()) {
    title += view::cat(
        {g.separator, status.layer == PadLayer::Modifier ? "layer 2 (modifier held)" : "layer 1"});
  }
  area.box(title, info.ascii, Role::Title);
  view::Area inner(canvas, x + 2, y + 1, w - 4, h - 2);
  const int iw = inner.width(), ih = inner.height();
  if (iw <= 0 || ih <= 0) return;
  const int hint_row = ih >= 3 ? ih - 1 : ih;
  if (hint_row < ih) {
    inner.put(0, hint_row, view::truncate(tester_hint(info, pg, g.separator), iw, g.ellipsis),
              Role::Dim);
  }

  int top = 0;
  auto say = [&](const std::string& text, Role role) {
    for (const std::string& line : view::wrap(text, iw)) {
      if (top < hint_row) inner.put(0, top, line, role);
      ++top;
    }
  };
  if (!status.enabled) {
    say("gamepads disabled (--no-joystick)", Role::Warn);
    say("the keyboard drives; start without --no-joystick to use a gamepad", Role::Dim);
    return;
  }
  if (status.pads.empty()) {
    say("no gamepad connected", Role::Warn);
    say("plug one in: it shows here as soon as SDL sees it (--list-joysticks lists them)",
        Role::Dim);
    if (!status.warning.empty()) say(status.warning, Role::Warn);
    return;
  }
  if (!info.gamepad.present) {
    say("the keymap has no [gamepad] part: the pads' inputs show, but do nothing", Role::Warn);
  }
  if (!status.warning.empty()) say(status.warning, Role::Warn);

  std::vector<PadView> views;
  for (const PadState& p : status.pads) {
    const bool active = p.instance_id == status.active_instance && status.active_instance >= 0;
    PadLayer layer = PadLayer::Base;
    if (active) {
      layer = status.layer;
    } else if (info.gamepad.modifier && pressed(p, *info.gamepad.modifier)) {
      layer = PadLayer::Modifier;
    }
    views.push_back({&p, layer, active});
  }
  const int rows = hint_row - top;
  if (rows <= 0) return;

  // Every pad in full where they fit: stacked in one column at full width, else side by side on
  // wide terminals, the roomiest layout that fits first.
  const int n = static_cast<int>(views.size());
  const int most_cols = std::clamp((iw + kColumnGap) / (kBlockMin + kColumnGap), 1, n);
  for (int density = 0; density <= 2; ++density) {
    for (int cols = 1; cols <= most_cols; ++cols) {
      const int cw = (iw - (cols - 1) * kColumnGap) / cols;
      struct Place {
        int col, row, h;
      };
      std::vector<Place> places;
      int c = 0, r = 0;
      bool fits = true;
      for (const PadView& v : views) {
        const int bh = Block{info, status, v, cw, density}.height();
        if (r > 0 && r + bh > rows) {
          ++c;
          r = 0;
        }
        if (c >= cols || bh > rows) {
          fits = false;
          break;
        }
        places.push_back({c, r, bh});
        r += bh + 1;
      }
      if (!fits) continue;
      for (std::size_t i = 0; i < views.size(); ++i) {
        view::Area block(canvas, x + 2 + places[i].col * (cw + kColumnGap),
                         y + 1 + top + places[i].row, cw, places[i].h);
        Block{info, status, views[i], cw, density}.draw(block, pg, g);
      }
      return;
    }
  }

  // Too many for the screen: the pad being handled in full (another than the leading one first,
  // so that a second pad can be checked while the first holds its deadman), the others a row each.
  std::size_t focus = 0;
  bool chosen = false;
  for (std::size_t i = 0; i < views.size() && !chosen; ++i) {
    if (!views[i].active && touched(info, views[i])) focus = i, chosen = true;
  }
  for (std::size_t i = 0; i < views.size() && !chosen; ++i) {
    if (views[i].active) focus = i, chosen = true;
  }
  int r = top;
  const int summaries = std::min(n - 1, std::max(0, rows / 3));
  int listed = 0;
  for (std::size_t i = 0; i < views.size() && listed < summaries; ++i) {
    if (i == focus) continue;
    view::Area line(canvas, x + 2, y + 1 + r, iw, 1);
    draw_summary(line, 0, views[i], g);
    ++r;
    ++listed;
  }
  if (listed < n - 1 && r < hint_row) {
    inner.put(0, r++,
              view::cat({"+", view::integer(static_cast<long long>(n - 1 - listed)),
                         " more pads (a larger terminal shows them)"}),
              Role::Dim);
  }
  const int room = hint_row - r;
  if (room <= 0) return;
  view::Area block(canvas, x + 2, y + 1 + r, iw, room);
  int density = 0;
  while (density < 2 && Block{info, status, views[focus], iw, density}.height() > room) ++density;
  const Block b{info, status, views[focus], iw, density};
  b.draw(block, pg, g);
  if (b.height() > room) area.put(w - 1, h - 2, g.down, Role::Dim);
}

}  // namespace snake
