// Text helpers shared by the views: widths, numbers, truncation, wrapping, glyphs.
#pragma once

// Private to the view: UTF-8, locale-independent number formatting, padding counted in cells, the
// glyph set (Unicode or ASCII), a clipping rectangle, and a row of pieces that shrink to fit.

#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "snake/view/console_view.hpp"
#include "snake/view/text_canvas.hpp"

namespace snake::view {

inline constexpr char32_t kReplacement = U'\uFFFD';

/// Decodes the code point at `i` and advances `i` past it. A malformed sequence gives U+FFFD and
/// advances past its maximal invalid prefix (Unicode's recommended practice), so one bad byte
/// costs one cell and never swallows the valid text after it.
char32_t decode_utf8(std::string_view s, std::size_t& i);
void append_utf8(std::string& out, char32_t ch);

/// The parts joined. Also sidesteps GCC 12's false -Wrestrict on "literal" + std::string&&.
std::string cat(std::initializer_list<std::string_view> parts);

/// `value` with `decimals` digits after the point, never "-0.0". Uses to_chars, so a curses
/// program that called setlocale() still gets a decimal point.
std::string fixed(double value, int decimals);
std::string integer(long long value);
std::string integer(std::size_t value);

/// `s` cut to `width` cells, ending in `ellipsis` when cut.
std::string truncate(std::string_view s, int width, std::string_view ellipsis);
/// `s` broken into lines of at most `width` cells, at spaces where it can (a word longer than a
/// line is split): nothing is cut.
std::vector<std::string> wrap(std::string_view s, int width);
std::string pad_left(std::string_view s, int width);   ///< right-aligned in `width` cells
std::string pad_right(std::string_view s, int width);  ///< left-aligned in `width` cells

/// A ground speed as an operator reads it: "12 cm/s" (one decimal under 10 cm/s), "1.20 m/s" from
/// 1 m/s; "-- m/s" when not finite.
std::string ground_speed(double m_s);
/// `deg` wrapped to (-180, 180].
double wrap_deg(double deg);
/// A heading for display, wrapped and rounded to the degree: "37°", ASCII "37 deg".
std::string heading_text(double deg, bool ascii);

/// Everything the views draw that is not ASCII, with its ASCII stand-in.
struct Glyphs {
  std::string_view arrow;  ///< a parameter ramping toward its target
  std::string_view degree;
  std::string_view up, down;  ///< more rows above / below
  std::string_view ellipsis;
  std::string_view head_to_tail;
  std::string_view approx;
  std::string_view separator;  ///< between items in a title or hint
  std::string_view cursor;     ///< the cursor row of a list
  std::string_view current;    ///< the gait in use, in the picker
  char32_t desired, actual, head;
  std::span<const char32_t> spark;  ///< sparkline levels, lowest first
};
const Glyphs& glyphs(bool ascii);

/// The picker's column that marks a sequence ("sequence" and a gap).
inline constexpr int kKindWidth = 10;
/// The picker's column that says where a source came from ("shipped", "user" and a gap).
inline constexpr int kOriginWidth = 9;
/// Whether the sources come from more than one folder (then the picker shows each one's).
inline bool mixed_origins(const ConsoleInfo& info) {
  for (const SourceInfo& s : info.sources) {
    if (!s.origin.empty() && s.origin != info.sources.front().origin) return true;
  }
  return false;
}

/// The selected motion source (LoopState::gait), or nullptr when the index is out of range.
const SourceInfo* selected_source(const ConsoleInfo& info, const LoopSnapshot& snapshot);

/// The first chord the keymap binds to `action` ("" when unbound); arguments are ignored.
std::string_view chord_for(const ConsoleInfo& info, std::string_view action);

/// The short reason shown in a lamp: parenthesised asides dropped, cut at the first ':'.
std::string short_reason(std::string_view reason);

/// A rectangle of the canvas; everything drawn through it is clipped to it, which is how each
/// piece of the screen keeps its promise not to draw outside its rectangle.
class Area {
 public:
  Area(TextCanvas& canvas, int x, int y, int w, int h);

  int width() const { return w_; }
  int height() const { return h_; }

  /// As TextCanvas::put in local coordinates; returns the cells written.
  int put(int col, int row, std::string_view text, Role role = Role::Normal, int max_width = -1);
  void put_char(int col, int row, char32_t ch, Role role = Role::Normal);
  void fill(int col, int row, int w, int h, char32_t ch = U' ', Role role = Role::Normal);
  void box(std::string_view title, bool ascii, Role role = Role::Dim);
  /// `text` right-aligned so that it ends at the right edge of the row (minus `margin`).
  void put_right(int row, std::string_view text, Role role, int margin = 0);

 private:
  TextCanvas& canvas_;
  int x_, y_, w_, h_;
};

/// One item of a status line in its alternative forms, widest first; an empty form drops it.
struct Piece {
  struct Form {
    std::string label;  ///< drawn dim before the value
    std::string value;
  };
  std::vector<Form> forms;
  Role role = Role::Normal;
  bool right = false;  ///< aligned to the right end of the row
  std::size_t form = 0;

  int width() const;
};

/// The next piece to shrink while a row is too wide: forms[form] of pieces[piece].
struct Shrink {
  std::size_t piece;
  std::size_t form;
};

/// Draws `pieces` on `row` of `area`, `gap` cells apart, applying `shrinks` in order until they
/// fit; a left piece that still does not fit is left out whole.
void draw_pieces(Area& area, int row, std::vector<Piece>& pieces, std::span<const Shrink> shrinks,
                 int gap);

}  // namespace snake::view

namespace snake::view {

/// The state as the badge shows it: "DISARMED", "ARMED", "RUNNING", "STOPPING", "FAULT", "STOP".
const char* state_word(MotionState state);

/// Whether the screen needs a banner line under the status bar (the reason must be readable in
/// full).
bool wants_banner(const LoopSnapshot& snapshot, const UiState& ui);
/// The banner never takes more rows than this (a reason is at most a few lines).
inline constexpr std::size_t kBannerMaxRows = 3;
/// The banner's lines at width `w` (none when !wants_banner): what the operator must see first,
/// in full: a stalled control loop, a latched stop or fault with its reason and the keys that
/// fix it, a failed recording, lost commands, why arming is refused.
std::vector<std::string> banner_lines(const ConsoleInfo& info, const LoopSnapshot& snapshot,
                                      const UiState& ui, int w);
/// The banner, banner_lines().size() rows from (x, y).
void draw_banner(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                 const LoopSnapshot& snapshot, const UiState& ui);

/// The status line (the footer's row) while the console asks or tells something: the state, the
/// stop key, then ui.notice (prominent) or the prompt with its cursor.
void draw_status_line(TextCanvas& canvas, int x, int y, int w, const ConsoleInfo& info,
                      const LoopSnapshot& snapshot, const UiState& ui);

/// The gait panel's parameter rows (cursor, value, target, range) inside the panel box at
/// (x, y, w, h), from box row `top` down; with `with_hint`, the last row says the range, the step
/// and the keys that adjust.
void draw_param_rows(TextCanvas& canvas, int x, int y, int w, int h, int top,
                     const ConsoleInfo& info, const LoopSnapshot& snapshot, const UiState& ui,
                     bool with_hint);
/// The running sequence's status (phase, keyframe or gait phase, mode, time left, progress, the
/// gate keys) from (x, y) in a `w` x `h` area; returns the rows used.
int draw_sequence_status(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                         const LoopSnapshot& snapshot);
/// Rows draw_sequence_status wants at inner width `w` (the layout grows the panel for them).
int sequence_status_rows(const ConsoleInfo& info, const LoopSnapshot& snapshot, int w);
/// The keys for the gates as the keymap binds them: "enter next  backspace back  ...".
std::string gate_keys(const ConsoleInfo& info);

/// Rows the teach-in screen takes of `h` at width `w`: all its keyframes where it can, leaving
/// `table_rows` for the servo table under it (the joints the operator shapes), never fewer rows
/// than one keyframe needs.
int teach_rows(const ConsoleInfo& info, const UiState& ui, int w, int h, int table_rows);

/// The gait panel's width on a `screen_w`-wide screen: enough for the gait's parameter paths in
/// full where the screen allows, the rest to the shape view.
int gait_panel_width(const ConsoleInfo& info, const LoopSnapshot& snapshot, int screen_w);

/// Rows the pinned start-up findings want at width `w`, at most 2 + `spare`.
int findings_rows(const LogBook& log, const std::vector<std::size_t>& findings, int w, int spare);
/// The pinned start-up findings: a title with the key that acknowledges them, then each one.
void draw_findings(TextCanvas& canvas, int x, int y, int w, int h, const ConsoleInfo& info,
                   const LogBook& log, const std::vector<std::size_t>& findings);

/// The role a log line of `kind` is drawn in.
Role log_role(EventKind kind);
inline constexpr int kLogTimeWidth = 8;  ///< "  1234.5s"
inline constexpr int kLogKindWidth = 7;  ///< "warning"
inline constexpr int kLogTextColumn = kLogTimeWidth + kLogKindWidth + 2;
/// A log line's time and kind at (col, row); its text goes at col + kLogTextColumn.
void put_log_head(Area& area, int col, int row, const LogEntry& e);

/// The help box's size on a screen of that size.
struct HelpBox {
  int w, h;
};
HelpBox help_box(const ConsoleInfo& info, int screen_w, int screen_h);

/// Replaces every non-ASCII cell with an ASCII stand-in (text from outside the view too: log
/// lines, gait descriptions), so an ASCII terminal never receives a byte it cannot show.
void to_ascii(TextCanvas& canvas);
char32_t ascii_stand_in(char32_t ch);

}  // namespace snake::view
