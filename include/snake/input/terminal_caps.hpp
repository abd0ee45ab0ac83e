#pragma once

#include <string_view>

namespace snake {

/// Whether the console may draw with Unicode (box drawing, blocks, ●, °) or must keep to ASCII.
/// Unicode needs both a UTF-8 locale (`codeset`, nl_langinfo(CODESET)) and a terminal that can
/// show it: its terminfo entry says so with U8 (`u8` = tigetnum("U8"): 1 yes, 0 no), or, without
/// U8, it is a colour terminal (`colors` = tigetnum("colors") >= 8: every such emulator in use
/// draws UTF-8) that is not a PC console with a code-page font (`term` ansi*, pcansi*, cons25*).
/// So vt100, vt220, dumb and ansi get ASCII whatever the locale says. Absent capabilities are
/// negative (tigetnum's -1 and -2).
bool terminal_draws_unicode(std::string_view codeset, std::string_view term, int colors, int u8);

}  // namespace snake
