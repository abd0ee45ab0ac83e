// Which characters the terminal can draw, decided from the locale and the terminfo entry.
#include "snake/input/terminal_caps.hpp"

#include <array>
#include <cctype>
#include <string>

namespace snake {

bool terminal_draws_unicode(std::string_view codeset, std::string_view term, int colors, int u8) {
  // glibc says "UTF-8"; other C libraries spell it "utf8" or "UTF8".
  std::string name;
  for (const char c : codeset) {
    if (c != '-') name += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (name != "utf8") return false;
  if (u8 >= 0) return u8 >= 1;
  // Colour terminals with a code-page font and no U8 to say so.
  constexpr std::array<std::string_view, 3> kCodePage = {"ansi", "pcansi", "cons25"};
  for (const std::string_view prefix : kCodePage) {
    if (term.starts_with(prefix)) return false;
  }
  return colors >= 8;
}

}  // namespace snake
