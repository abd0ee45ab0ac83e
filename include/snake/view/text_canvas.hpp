#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace snake {

/// What a cell means; the terminal adapter maps each role to a colour (or to bold/reverse
/// without colour) in one place. Views never name colours.
enum class Role : std::uint8_t {
  Normal,
  Dim,        ///< labels, units, borders
  Title,      ///< panel titles, column headers
  Ok,         ///< a lamp that is fine, RUNNING
  Warn,       ///< warm, clamping, derating, ARMED
  Fault,      ///< FAULT, STOP, hardware errors, hot
  Stale,      ///< readings that are old
  Highlight,  ///< the cursor row, the selected gait
  Inverse,    ///< the state badge: must read at a glance, with or without colour
};

/// An off-screen grid of character cells (one Unicode code point each) with a role per cell.
/// Views draw into it; the TUI copies it to the terminal; tests compare its text.
class TextCanvas {
 public:
  struct Cell {
    char32_t ch = U' ';
    Role role = Role::Normal;
  };

  TextCanvas(int width, int height);

  int width() const { return width_; }
  int height() const { return height_; }

  /// Writes UTF-8 `text` from (x, y), clipped to the canvas (and to `max_width` cells when >= 0).
  /// Returns the number of cells written.
  int put(int x, int y, std::string_view text, Role role = Role::Normal, int max_width = -1);
  void put_char(int x, int y, char32_t ch, Role role = Role::Normal);
  void fill(int x, int y, int w, int h, char32_t ch = U' ', Role role = Role::Normal);
  /// A box with a title in its top border: ┌ title ──┐ (ASCII +-| when `ascii`).
  void box(int x, int y, int w, int h, std::string_view title = {}, Role role = Role::Dim,
           bool ascii = false);

  const Cell& at(int x, int y) const { return cells_[static_cast<std::size_t>(y * width_ + x)]; }

  /// The text, one line per row, trailing spaces removed, joined by '\n' (golden files).
  std::string to_text() const;
  /// One line of the text (UTF-8), trailing spaces kept.
  std::string row_text(int y) const;

 private:
  int width_;
  int height_;
  std::vector<Cell> cells_;
};

/// Number of code points in UTF-8 text (what put() counts as cells).
int text_width(std::string_view utf8);

}  // namespace snake
