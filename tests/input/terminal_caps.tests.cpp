// ASCII or Unicode drawing from the locale and the terminal's terminfo entry.

#include "snake/input/terminal_caps.hpp"

#include <catch2/catch.hpp>

using namespace snake;

TEST_CASE("Unicode needs a UTF-8 locale and a terminal that can draw it", "[input]") {
  // As Debian 12's terminfo describes them: name, colors, U8.
  CHECK(terminal_draws_unicode("UTF-8", "xterm-256color", 256, -1));
  CHECK(terminal_draws_unicode("UTF-8", "xterm", 8, -1));
  CHECK(terminal_draws_unicode("UTF-8", "tmux-256color", 256, 1));
  CHECK(terminal_draws_unicode("UTF-8", "linux", 8, 1));
  CHECK(terminal_draws_unicode("UTF-8", "screen", 8, 1));
  CHECK(terminal_draws_unicode("utf8", "rxvt", 8, -1));
  CHECK(terminal_draws_unicode("UTF-8", "some-mono-utf8", -1, 1));  // U8 alone suffices
  // vt100, vt220, dumb (no colours), ansi (colours, but a code-page font): ASCII.
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "vt100", -1, -1));
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "vt220", -1, -1));
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "dumb", -1, -1));
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "ansi", 8, -1));
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "cons25", 8, -1));
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "vt100", -2, -2));
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "mono", 2, -1));
  // U8#0 says no, colours or not.
  CHECK_FALSE(terminal_draws_unicode("UTF-8", "xterm-256color", 256, 0));
  // A non-UTF-8 locale: ASCII even on a UTF-8 colour terminal.
  CHECK_FALSE(terminal_draws_unicode("ANSI_X3.4-1968", "xterm-256color", 256, 1));
  CHECK_FALSE(terminal_draws_unicode("ISO-8859-1", "xterm", 8, -1));
  CHECK_FALSE(terminal_draws_unicode("", "xterm", 256, -1));
}
