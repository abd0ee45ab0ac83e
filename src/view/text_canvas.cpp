// The off-screen canvas views draw into: cells with a character and a role.
#include "snake/view/text_canvas.hpp"

#include <algorithm>

#include "view_text.hpp"

namespace snake {
namespace {

/// What a cell may hold: control characters would move the terminal's cursor or change its
/// modes, so they never reach a cell (a tab becomes a space, the rest U+FFFD).
char32_t printable(char32_t ch) {
  if (ch == U'\t') return U' ';
  if (ch < 0x20 || (ch >= 0x7F && ch < 0xA0)) return view::kReplacement;
  return ch;
}

}  // namespace

int text_width(std::string_view utf8) {
  int n = 0;
  for (std::size_t i = 0; i < utf8.size(); ++n) view::decode_utf8(utf8, i);
  return n;
}

TextCanvas::TextCanvas(int width, int height)
    : width_(std::max(0, width)),
      height_(std::max(0, height)),
      cells_(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_)) {}

int TextCanvas::put(int x, int y, std::string_view text, Role role, int max_width) {
  if (y < 0 || y >= height_) return 0;
  int written = 0;
  int col = x;
  std::size_t i = 0;
  while (i < text.size() && col < width_) {
    if (max_width >= 0 && col - x >= max_width) break;
    const char32_t ch = view::decode_utf8(text, i);
    if (col >= 0) {
      cells_[static_cast<std::size_t>(y * width_ + col)] = Cell{printable(ch), role};
      ++written;
    }
    ++col;
  }
  return written;
}

void TextCanvas::put_char(int x, int y, char32_t ch, Role role) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  cells_[static_cast<std::size_t>(y * width_ + x)] = Cell{printable(ch), role};
}

void TextCanvas::fill(int x, int y, int w, int h, char32_t ch, Role role) {
  const int x0 = std::max(0, x), y0 = std::max(0, y);
  const int x1 = std::min(width_, x + w), y1 = std::min(height_, y + h);
  for (int r = y0; r < y1; ++r) {
    for (int c = x0; c < x1; ++c) cells_[static_cast<std::size_t>(r * width_ + c)] = {ch, role};
  }
}

void TextCanvas::box(int x, int y, int w, int h, std::string_view title, Role role, bool ascii) {
  if (w < 2 || h < 2) return;
  const char32_t horizontal = ascii ? U'-' : U'─';
  const char32_t vertical = ascii ? U'|' : U'│';
  const char32_t corner = U'+';
  put_char(x, y, ascii ? corner : U'┌', role);
  put_char(x + w - 1, y, ascii ? corner : U'┐', role);
  put_char(x, y + h - 1, ascii ? corner : U'└', role);
  put_char(x + w - 1, y + h - 1, ascii ? corner : U'┘', role);
  for (int c = x + 1; c < x + w - 1; ++c) {
    put_char(c, y, horizontal, role);
    put_char(c, y + h - 1, horizontal, role);
  }
  for (int r = y + 1; r < y + h - 1; ++r) {
    put_char(x, r, vertical, role);
    put_char(x + w - 1, r, vertical, role);
  }
  // " title " after one border cell, leaving at least one before the corner.
  const int room = w - 5;
  if (title.empty() || room <= 0) return;
  const std::string shown = view::truncate(title, room, ascii ? "~" : "…");
  put_char(x + 1, y, U' ', role);
  const int n = put(x + 2, y, shown, Role::Title);
  put_char(x + 2 + n, y, U' ', role);
}

std::string TextCanvas::row_text(int y) const {
  std::string out;
  if (y < 0 || y >= height_) return out;
  for (int x = 0; x < width_; ++x) view::append_utf8(out, at(x, y).ch);
  return out;
}

std::string TextCanvas::to_text() const {
  std::string out;
  for (int y = 0; y < height_; ++y) {
    std::string line = row_text(y);
    line.erase(line.find_last_not_of(' ') + 1);
    if (y > 0) out += '\n';
    out += line;
  }
  return out;
}

}  // namespace snake
