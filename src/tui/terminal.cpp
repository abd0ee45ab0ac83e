// The curses adapter: the only code that includes curses.h. It reads the terminal's keys (the
// kitty keyboard protocol when the terminal has it) into key events for the key handler, and
// copies the pure views' text canvas to the terminal, only the cells that changed.

#include "terminal.hpp"

#include <curses.h>
#include <langinfo.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <clocale>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "snake/input/kitty_keys.hpp"
#include "snake/input/terminal_caps.hpp"

namespace snake {
namespace {

constexpr int kEscDelayMs = 25;  // ncurses waits a full second after ESC by default
// The rest of a key's escape sequence arrives together with its start; over a slow link it may
// lag a little. A lone ESC after this long is the esc key.
constexpr auto kSequenceWait = std::chrono::milliseconds(kEscDelayMs);
// How long the terminal gets to answer the kitty protocol query at start.
constexpr int kDetectTimeoutMs = 150;

/// Colour pairs, one per role, defined in one place.
enum Pair : short { kPairOk = 1, kPairWarn, kPairFault, kPairStale, kPairTitle, kPairHighlight };

volatile std::sig_atomic_t g_curses_active = 0;
volatile std::sig_atomic_t g_kitty_active = 0;  // the kitty keyboard flags were pushed
termios g_saved_termios{};  // the terminal's settings before curses, for the crash path

/// Restores the terminal on the way out of a crash, then lets the signal do what it does.
/// Only async-signal-safe calls (endwin() is not): the saved terminal settings, and the escape
/// sequences that leave the alternate screen and show the cursor. No stop frame can be sent
/// from here; the servos' Bus Watchdog, set while armed, stops them when the bus goes quiet.
extern "C" void restore_and_reraise(int sig) {
  if (g_curses_active) {
    // The keyboard mode is popped before the alternate screen is left: each screen has its own.
    static const char kPopKeyboard[] = "\033[<u";
    static const char kReset[] = "\033[0m\033[?25h\033[?1049l\r\n";
    tcsetattr(STDIN_FILENO, TCSANOW, &g_saved_termios);
    if (g_kitty_active) {
      const ssize_t ignored = write(STDOUT_FILENO, kPopKeyboard, sizeof kPopKeyboard - 1);
      (void)ignored;
    }
    const ssize_t ignored = write(STDOUT_FILENO, kReset, sizeof kReset - 1);
    (void)ignored;
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

/// Owns curses: initialised in the constructor, always ended in the destructor (normal return,
/// exception, or signal-driven quit).
class Screen {
 public:
  Screen(bool want_colour, bool kitty) : kitty_(kitty) {
    std::setlocale(LC_ALL, "");
    tcgetattr(STDIN_FILENO, &g_saved_termios);
    initscr();
    g_curses_active = 1;
    for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE}) std::signal(sig, restore_and_reraise);
    cbreak();  // Ctrl-C still raises SIGINT: the console stops and restores the terminal
    noecho();
    // With the kitty protocol the key parser reads the raw bytes (ncurses knows none of its
    // sequences); otherwise ncurses decodes the terminal's keys from terminfo.
    keypad(stdscr, kitty_ ? FALSE : TRUE);
    nodelay(stdscr, FALSE);
    curs_set(0);
    set_escdelay(kEscDelayMs);
    colour_ = want_colour && has_colors();
    if (colour_) {
      start_color();
      use_default_colors();
      init_pair(kPairOk, COLOR_GREEN, -1);
      init_pair(kPairWarn, COLOR_YELLOW, -1);
      init_pair(kPairFault, COLOR_RED, -1);
      init_pair(kPairStale, COLOR_BLUE, -1);
      init_pair(kPairTitle, COLOR_CYAN, -1);
      init_pair(kPairHighlight, COLOR_BLACK, COLOR_CYAN);
    }
    if (kitty_) {
      refresh();  // the alternate screen is on: the flags are pushed onto its stack
      write_raw(kitty::push(kitty::kConsoleFlags));
      g_kitty_active = 1;
    }
  }
  ~Screen() {
    if (kitty_) {
      write_raw(kitty::kPop);
      g_kitty_active = 0;
    }
    endwin();
    g_curses_active = 0;
  }
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;

  bool colour() const { return colour_; }
  bool kitty() const { return kitty_; }

  /// Waits up to `timeout` for a key; ERR when none.
  int key(std::chrono::milliseconds timeout) {
    ::timeout(static_cast<int>(timeout.count()));
    return getch();
  }

  void size(int& w, int& h) const { getmaxyx(stdscr, h, w); }

  void draw(const TextCanvas& canvas) {
    int w = 0, h = 0;
    size(w, h);
    // Only cells that changed since the last frame go to curses: most of the screen is the same
    // from one frame to the next, and an idle console should cost next to nothing.
    const bool full = last_.width() != canvas.width() || last_.height() != canvas.height();
    if (full) erase();
    for (int y = 0; y < canvas.height() && y < h; ++y) {
      for (int x = 0; x < canvas.width() && x < w; ++x) {
        // The bottom-right cell scrolls some terminals: leave it.
        if (y == h - 1 && x == w - 1) continue;
        const TextCanvas::Cell& c = canvas.at(x, y);
        if (!full) {
          const TextCanvas::Cell& before = last_.at(x, y);
          if (before.ch == c.ch && before.role == c.role) continue;
        }
        wchar_t text[2] = {static_cast<wchar_t>(c.ch), L'\0'};
        cchar_t cell;
        short pair = 0;
        const attr_t attr = attributes(c.role, pair);
        setcchar(&cell, text, attr, pair, nullptr);
        mvadd_wch(y, x, &cell);
      }
    }
    refresh();
    last_ = canvas;
  }

 private:
  /// Every role must read without colour too: attributes carry the meaning, colour adds to it.
  attr_t attributes(Role role, short& pair) const {
    pair = 0;
    switch (role) {
      case Role::Normal:
        return A_NORMAL;
      case Role::Dim:
        return A_DIM;
      case Role::Title:
        pair = colour_ ? kPairTitle : 0;
        return A_BOLD;
      case Role::Ok:
        pair = colour_ ? kPairOk : 0;
        return A_BOLD;
      case Role::Warn:
        pair = colour_ ? kPairWarn : 0;
        return A_BOLD;
      case Role::Fault:
        pair = colour_ ? kPairFault : 0;
        return A_BOLD | (colour_ ? A_NORMAL : A_UNDERLINE);
      case Role::Stale:
        pair = colour_ ? kPairStale : 0;
        return A_DIM;
      case Role::Highlight:
        pair = colour_ ? kPairHighlight : 0;
        return colour_ ? A_NORMAL : A_REVERSE;
      case Role::Inverse:
        return A_REVERSE | A_BOLD;
    }
    return A_NORMAL;
  }

  static void write_raw(std::string_view bytes) {
    std::fflush(stdout);
    while (!bytes.empty()) {
      const ssize_t n = write(STDOUT_FILENO, bytes.data(), bytes.size());
      if (n <= 0) return;
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
  }

  bool kitty_ = false;
  bool colour_ = false;
  TextCanvas last_{0, 0};  ///< what the terminal shows now
};

/// The chord name of a curses key, as keymaps write it; empty for keys no keymap can name.
std::string chord_of(int key) {
  switch (key) {
    case ' ':
      return "space";
    case '\n':
    case '\r':
    case KEY_ENTER:
      return "enter";
    case '\t':
      return "tab";
    case 27:
      return "esc";
    case KEY_BACKSPACE:
    case 127:
    case 8:
      return "backspace";
    case KEY_DC:
      return "delete";
    case KEY_IC:
      return "insert";
    case KEY_HOME:
      return "home";
    case KEY_END:
      return "end";
    case KEY_PPAGE:
      return "pgup";
    case KEY_NPAGE:
      return "pgdn";
    case KEY_UP:
      return "up";
    case KEY_DOWN:
      return "down";
    case KEY_LEFT:
      return "left";
    case KEY_RIGHT:
      return "right";
    default:
      break;
  }
  // Built by appending: `"f" + std::to_string(n)` trips a false -Wrestrict in g++ 12.
  std::string name;
  for (int f = 1; f <= 12; ++f) {
    if (key == KEY_F(f)) return name.append("f").append(std::to_string(f));
  }
  if (key >= 1 && key <= 26)
    return name.append("ctrl+").append(1, static_cast<char>('a' + key - 1));
  if (key > 32 && key < 127) return std::string(1, static_cast<char>(key));
  return {};
}

/// Whether the terminal speaks the kitty keyboard protocol: asks (the flags, then the device
/// attributes) and reads the replies for a short while. Before curses starts, on the raw tty.
/// SNAKE_NO_KITTY=1 skips the question (a terminal that misbehaves on it, a slow link).
bool detect_kitty() {
  const char* off = std::getenv("SNAKE_NO_KITTY");
  if (off != nullptr && off[0] != '\0' && std::strcmp(off, "0") != 0) return false;
  if (isatty(STDIN_FILENO) == 0 || isatty(STDOUT_FILENO) == 0) return false;
  termios saved{};
  if (tcgetattr(STDIN_FILENO, &saved) != 0) return false;
  termios raw = saved;
  raw.c_lflag &= ~static_cast<tcflag_t>(ICANON | ECHO);
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  tcsetattr(STDIN_FILENO, TCSANOW, &raw);
  const ssize_t sent = write(STDOUT_FILENO, kitty::kQuery.data(), kitty::kQuery.size());
  std::string replies;
  KittyDetection found;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(kDetectTimeoutMs);
  while (sent > 0 && found.state == KittyDetection::State::Waiting) {
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd in{STDIN_FILENO, POLLIN, 0};
    if (poll(&in, 1, static_cast<int>(left.count())) <= 0) continue;
    char buf[256];
    const ssize_t n = read(STDIN_FILENO, buf, sizeof buf);
    if (n <= 0) break;
    replies.append(buf, static_cast<std::size_t>(n));
    found = parse_kitty_detection(replies);
  }
  tcsetattr(STDIN_FILENO, TCSANOW, &saved);
  return found.state == KittyDetection::State::Supported || found.flags_reply;
}

/// Reads what the terminal sent into key events. ncurses decodes the keys terminfo knows; an
/// ESC it did not match (an unknown sequence, a late reply to the start-up query) and every byte
/// in kitty mode go through the key parser, which never turns a reply into keys.
class KeyReader {
 public:
  explicit KeyReader(Screen& screen) : screen_(screen) {}

  /// The events that `first` (a getch() result, not ERR) starts; `resized` set on KEY_RESIZE.
  std::vector<KeyEvent> read(int first, bool& resized) {
    std::vector<KeyEvent> events;
    if (!screen_.kitty() && first != 27) {
      add_curses_key(first, events, resized);
      return events;
    }
    std::string bytes;
    collect(first, bytes, events, resized);
    drain(bytes, events, resized);
    parser_.feed(bytes, events);
    if (parser_.pending()) {
      // The rest of a sequence may lag: wait a little for it, then a lone ESC is esc.
      bytes.clear();
      const int next = screen_.key(kSequenceWait);
      if (next != ERR) {
        collect(next, bytes, events, resized);
        drain(bytes, events, resized);
        parser_.feed(bytes, events);
      }
      if (parser_.pending()) parser_.flush(events);
    }
    return events;
  }

 private:
  /// Everything already waiting, without blocking.
  void drain(std::string& bytes, std::vector<KeyEvent>& events, bool& resized) {
    for (int i = 0; i < 512; ++i) {
      const int c = screen_.key(std::chrono::milliseconds(0));
      if (c == ERR) return;
      collect(c, bytes, events, resized);
    }
  }

  void collect(int c, std::string& bytes, std::vector<KeyEvent>& events, bool& resized) {
    if (c >= 0 && c < 256) {
      bytes += static_cast<char>(c);
    } else {
      // A key ncurses decoded itself: what came before it first.
      parser_.feed(bytes, events);
      bytes.clear();
      add_curses_key(c, events, resized);
    }
  }

  static void add_curses_key(int c, std::vector<KeyEvent>& events, bool& resized) {
    if (c == KEY_RESIZE) {
      resized = true;  // ncurses handles SIGWINCH itself; the screen redraws at the new size
      return;
    }
    KeyEvent e;
    e.chord = chord_of(c);
    if (!e.chord.empty()) events.push_back(std::move(e));
  }

  Screen& screen_;
  KittyKeyParser parser_;
};

}  // namespace

struct Terminal::Impl {
  explicit Impl(bool want_colour, bool kitty) : screen(want_colour, kitty), reader(screen) {}
  Screen screen;
  KeyReader reader;
  bool unicode = true;
};

Terminal::Terminal(bool want_colour) {
  std::setlocale(LC_ALL, "");
  const char* codeset = nl_langinfo(CODESET);
  const std::string codeset_name = codeset != nullptr ? codeset : "";
  const bool kitty = detect_kitty();
  impl_ = std::make_unique<Impl>(want_colour, kitty);
  const char* term = termname();
  impl_->unicode = terminal_draws_unicode(codeset_name, term != nullptr ? term : "",
                                          tigetnum("colors"), tigetnum("U8"));
}

Terminal::~Terminal() = default;

bool Terminal::colour() const {
  return impl_->screen.colour();
}
bool Terminal::draws_unicode() const {
  return impl_->unicode;
}

std::vector<KeyEvent> Terminal::keys(std::chrono::milliseconds timeout, bool& any) {
  any = false;
  const int key = impl_->screen.key(timeout);
  if (key == ERR) return {};
  any = true;
  bool resized = false;  // ncurses handles SIGWINCH itself; the next draw has the new size
  return impl_->reader.read(key, resized);
}

void Terminal::size(int& w, int& h) const {
  impl_->screen.size(w, h);
}
void Terminal::draw(const TextCanvas& canvas) {
  impl_->screen.draw(canvas);
}

bool raise_unbound_interrupt(const KeyEvent& key, const Keymap& keymap) {
  if (key.chord != "ctrl+c" || keymap.find("ctrl+c") != nullptr) return false;
  std::raise(SIGINT);
  return true;
}

std::chrono::milliseconds wait_until(std::chrono::steady_clock::time_point next_frame) {
  const auto now = std::chrono::steady_clock::now();
  return next_frame > now ? std::chrono::ceil<std::chrono::milliseconds>(next_frame - now)
                          : std::chrono::milliseconds(0);
}

}  // namespace snake
