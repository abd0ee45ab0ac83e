// Text helpers shared by the views: widths, numbers, truncation, wrapping, glyphs.
#include "view_text.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>

namespace snake::view {

char32_t decode_utf8(std::string_view s, std::size_t& i) {
  const auto b0 = static_cast<unsigned char>(s[i++]);
  if (b0 < 0x80) return b0;
  int need = 0;
  char32_t cp = 0;
  // The second byte's range excludes overlong forms, surrogates and code points past U+10FFFF.
  unsigned char lo = 0x80, hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    need = 1;
    cp = b0 & 0x1Fu;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    need = 2;
    cp = b0 & 0x0Fu;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    need = 3;
    cp = b0 & 0x07u;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return kReplacement;
  }
  for (int k = 0; k < need; ++k) {
    if (i >= s.size()) return kReplacement;
    const auto b = static_cast<unsigned char>(s[i]);
    if (b < lo || b > hi) return kReplacement;  // b starts the next sequence: not consumed
    lo = 0x80;
    hi = 0xBF;
    cp = (cp << 6) | (b & 0x3Fu);
    ++i;
  }
  return cp;
}

void append_utf8(std::string& out, char32_t ch) {
  auto byte = [&out](char32_t v) {
    out.push_back(static_cast<char>(static_cast<unsigned char>(v)));
  };
  if (ch < 0x80) {
    byte(ch);
  } else if (ch < 0x800) {
    byte(0xC0 | (ch >> 6));
    byte(0x80 | (ch & 0x3F));
  } else if (ch < 0x10000) {
    byte(0xE0 | (ch >> 12));
    byte(0x80 | ((ch >> 6) & 0x3F));
    byte(0x80 | (ch & 0x3F));
  } else {
    byte(0xF0 | (ch >> 18));
    byte(0x80 | ((ch >> 12) & 0x3F));
    byte(0x80 | ((ch >> 6) & 0x3F));
    byte(0x80 | (ch & 0x3F));
  }
}

std::string cat(std::initializer_list<std::string_view> parts) {
  std::size_t n = 0;
  for (const std::string_view p : parts) n += p.size();
  std::string out;
  out.reserve(n);
  for (const std::string_view p : parts) out += p;
  return out;
}

std::string fixed(double value, int decimals) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  // Rounds first so that -0.04 prints as 0.0, not -0.0.
  const double scale = std::pow(10.0, decimals);
  double rounded = std::round(value * scale) / scale;
  if (rounded == 0.0) rounded = 0.0;
  std::array<char, 64> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), rounded,
                               std::chars_format::fixed, decimals);
  if (r.ec != std::errc{}) return "?";
  return std::string(buf.data(), r.ptr);
}

std::string ground_speed(double m_s) {
  if (!std::isfinite(m_s)) return "-- m/s";
  const double a = std::abs(m_s);
  if (a >= 1.0) return fixed(m_s, 2) + " m/s";
  return fixed(m_s * 100.0, a < 0.0995 ? 1 : 0) + " cm/s";
}

double wrap_deg(double deg) {
  if (!std::isfinite(deg)) return deg;
  double w = std::fmod(deg, 360.0);
  if (w > 180.0) w -= 360.0;
  if (w <= -180.0) w += 360.0;
  return w;
}

std::string heading_text(double deg, bool ascii) {
  if (!std::isfinite(deg)) return "--";
  // Rounded before wrapping, so 179.6 shows as 180, never as -180.
  const double shown = wrap_deg(std::round(deg));
  return fixed(shown, 0) + (ascii ? " deg" : "°");
}

std::string integer(long long value) {
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), r.ptr);
}

std::string integer(std::size_t value) {
  std::array<char, 24> buf{};
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  return std::string(buf.data(), r.ptr);
}

std::string truncate(std::string_view s, int width, std::string_view ellipsis) {
  if (width <= 0) return {};
  if (text_width(s) <= width) return std::string(s);
  const int keep = std::max(0, width - text_width(ellipsis));
  std::size_t i = 0;
  for (int n = 0; n < keep && i < s.size(); ++n) decode_utf8(s, i);
  std::string out(s.substr(0, i));
  if (keep > 0 || text_width(ellipsis) <= width) out += ellipsis;
  return out;
}

std::vector<std::string> wrap(std::string_view s, int width) {
  std::vector<std::string> lines;
  if (width <= 0) return lines;
  while (text_width(s) > width) {
    // The byte offset of the first cell past the line, and the last space before it.
    std::size_t i = 0, space = std::string_view::npos;
    for (int n = 0; n < width && i < s.size(); ++n) {
      if (s[i] == ' ') space = i;
      decode_utf8(s, i);
    }
    if (i < s.size() && s[i] == ' ') space = i;
    const std::size_t cut = space != std::string_view::npos && space > 0 ? space : i;
    lines.emplace_back(s.substr(0, cut));
    s.remove_prefix(cut);
    while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  }
  if (!s.empty() || lines.empty()) lines.emplace_back(s);
  return lines;
}

std::string pad_left(std::string_view s, int width) {
  const int n = text_width(s);
  std::string out(static_cast<std::size_t>(std::max(0, width - n)), ' ');
  out += s;
  return out;
}

std::string pad_right(std::string_view s, int width) {
  std::string out(s);
  out.append(static_cast<std::size_t>(std::max(0, width - text_width(s))), ' ');
  return out;
}

namespace {

constexpr std::array<char32_t, 8> kSparkUnicode = {U'▁', U'▂', U'▃', U'▄', U'▅', U'▆', U'▇', U'█'};
constexpr std::array<char32_t, 5> kSparkAscii = {U'_', U'.', U'-', U'=', U'#'};

const Glyphs kUnicode{"→",   "°", "↑", "↓",  "…",  "head→tail", "≈",
                      " · ", "▶", "●", U'·', U'●', U'◉',        kSparkUnicode};
const Glyphs kAscii{"->",  "",  "^", "v",  "~",  "head-tail", "=",
                    " | ", ">", "*", U'.', U'o', U'@',        kSparkAscii};

}  // namespace

const Glyphs& glyphs(bool ascii) {
  return ascii ? kAscii : kUnicode;
}

const SourceInfo* selected_source(const ConsoleInfo& info, const LoopSnapshot& snapshot) {
  return snapshot.gait < info.sources.size() ? &info.sources[snapshot.gait] : nullptr;
}

std::string_view chord_for(const ConsoleInfo& info, std::string_view action) {
  for (const KeyHelp& k : info.keys) {
    const std::string_view name = std::string_view(k.action).substr(0, k.action.find(' '));
    if (name == action) return k.chord;
  }
  return {};
}

std::string short_reason(std::string_view reason) {
  std::string out;
  int depth = 0;
  for (const char c : reason) {
    if (c == ':' && depth == 0) break;
    if (c == '(') {
      ++depth;
    } else if (c == ')' && depth > 0) {
      --depth;
    } else if (depth == 0) {
      // Dropping an aside leaves two spaces behind.
      if (c == ' ' && !out.empty() && out.back() == ' ') continue;
      out.push_back(c);
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

Area::Area(TextCanvas& canvas, int x, int y, int w, int h)
    : canvas_(canvas), x_(x), y_(y), w_(std::max(0, w)), h_(std::max(0, h)) {}

int Area::put(int col, int row, std::string_view text, Role role, int max_width) {
  if (row < 0 || row >= h_ || col >= w_) return 0;
  std::size_t i = 0;
  // Skips what lies left of the area, so text starting outside it is clipped, not shifted.
  while (col < 0 && i < text.size()) {
    decode_utf8(text, i);
    ++col;
    if (max_width > 0) --max_width;
  }
  int room = w_ - col;
  if (max_width >= 0) room = std::min(room, max_width);
  if (room <= 0) return 0;
  return canvas_.put(x_ + col, y_ + row, text.substr(i), role, room);
}

void Area::put_char(int col, int row, char32_t ch, Role role) {
  if (col < 0 || row < 0 || col >= w_ || row >= h_) return;
  canvas_.put_char(x_ + col, y_ + row, ch, role);
}

void Area::fill(int col, int row, int w, int h, char32_t ch, Role role) {
  const int c0 = std::max(0, col), r0 = std::max(0, row);
  const int c1 = std::min(w_, col + w), r1 = std::min(h_, row + h);
  if (c1 <= c0 || r1 <= r0) return;
  canvas_.fill(x_ + c0, y_ + r0, c1 - c0, r1 - r0, ch, role);
}

void Area::box(std::string_view title, bool ascii, Role role) {
  canvas_.box(x_, y_, w_, h_, title, role, ascii);
}

void Area::put_right(int row, std::string_view text, Role role, int margin) {
  put(w_ - margin - text_width(text), row, text, role);
}

int Piece::width() const {
  const Form& f = forms[form];
  const int l = text_width(f.label), v = text_width(f.value);
  return l + v + (l > 0 && v > 0 ? 1 : 0);
}

void draw_pieces(Area& area, int row, std::vector<Piece>& pieces, std::span<const Shrink> shrinks,
                 int gap) {
  auto total = [&] {
    int sum = 0, shown = 0;
    for (const Piece& p : pieces) {
      const int w = p.width();
      if (w == 0) continue;
      sum += w;
      ++shown;
    }
    return sum + gap * std::max(0, shown - 1);
  };
  std::vector<Shrink> undo;  // the form each applied step replaced
  for (const Shrink& s : shrinks) {
    if (total() <= area.width()) break;
    if (s.piece < pieces.size() && s.form < pieces[s.piece].forms.size() &&
        s.form > pieces[s.piece].form) {
      undo.push_back({s.piece, pieces[s.piece].form});
      pieces[s.piece].form = s.form;
    }
  }
  // A late step may have freed enough room for an earlier one not to be needed after all.
  if (!undo.empty()) undo.pop_back();  // the step that made it fit stays
  for (auto it = undo.rbegin(); it != undo.rend(); ++it) {
    Piece& p = pieces[it->piece];
    const std::size_t now = p.form;
    p.form = it->form;
    if (total() > area.width()) p.form = now;
  }
  // Right-aligned pieces are placed first: they matter more (the rate).
  auto draw = [&](const Piece& p, int col, int limit) {
    const Piece::Form& f = p.forms[p.form];
    int c = col;
    if (!f.label.empty()) {
      c += area.put(c, row, f.label, Role::Dim, std::max(0, limit - c));
      if (!f.value.empty()) ++c;
    }
    area.put(c, row, f.value, p.role, std::max(0, limit - c));
  };
  int right = area.width();
  for (auto it = pieces.rbegin(); it != pieces.rend(); ++it) {
    if (!it->right || it->width() == 0) continue;
    right -= it->width();
    draw(*it, right, right + it->width());
    right -= gap;
  }
  // A piece is drawn whole or not at all: a label cut from its value ("ovr") reads as nothing.
  int col = 0;
  for (const Piece& p : pieces) {
    if (p.right || p.width() == 0) continue;
    if (col + p.width() > right) continue;  // a later, smaller piece may still fit
    draw(p, col, right);
    col += p.width() + gap;
  }
}

char32_t ascii_stand_in(char32_t ch) {
  if (ch < 0x80) return ch;
  switch (ch) {
    case U'→':
    case U'▶':
    case U'›':
      return U'>';
    case U'←':
    case U'‹':
      return U'<';
    case U'↑':
      return U'^';
    case U'↓':
      return U'v';
    case U'…':
    case U'≈':
      return U'~';
    case U'·':
    case U'•':
      return U'.';
    case U'●':
    case U'°':
      return U'o';
    case U'◉':
      return U'@';
    case U'—':
    case U'–':
    case U'─':
    case U'━':
      return U'-';
    case U'│':
    case U'┃':
      return U'|';
    case U'┌':
    case U'┐':
    case U'└':
    case U'┘':
    case U'├':
    case U'┤':
    case U'┬':
    case U'┴':
    case U'┼':
      return U'+';
    case U'█':
      return U'#';
    case U'‘':
    case U'’':
      return U'\'';
    case U'“':
    case U'”':
      return U'"';
    default:
      break;
  }
  if (ch >= U'▁' && ch <= U'▇') return U'=';  // the sparkline's lower blocks
  return U'?';
}

void to_ascii(TextCanvas& canvas) {
  for (int y = 0; y < canvas.height(); ++y) {
    for (int x = 0; x < canvas.width(); ++x) {
      const TextCanvas::Cell& c = canvas.at(x, y);
      if (c.ch >= 0x80) canvas.put_char(x, y, ascii_stand_in(c.ch), c.role);
    }
  }
}

}  // namespace snake::view
