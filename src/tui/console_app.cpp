// The curses adapter: the only code that includes curses.h. It turns key presses into actions of
// the active keymap, and copies the pure views' text canvas to the terminal at most 30 times a
// second. The control loop runs on its own thread; nothing here can stall it.

#include "snake/tui/console_app.hpp"

#include <curses.h>
#include <langinfo.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <clocale>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <string>
#include <thread>

#include "snake/core/process_clock.hpp"

namespace snake {
namespace {

constexpr auto kFrame = std::chrono::milliseconds(33);  // at most ~30 redraws per second
// With nothing moving, the screen changes slowly (a clock, a temperature): 10 redraws a second
// keep it current and keep an idle console cheap.
constexpr auto kIdleFrame = std::chrono::milliseconds(100);
constexpr int kEscDelayMs = 25;  // ncurses waits a full second after ESC by default

/// Colour pairs, one per role, defined in one place.
enum Pair : short { kPairOk = 1, kPairWarn, kPairFault, kPairStale, kPairTitle, kPairHighlight };

volatile std::sig_atomic_t g_curses_active = 0;
termios g_saved_termios{};  // the terminal's settings before curses, for the crash path

/// Restores the terminal on the way out of a crash, then lets the signal do what it does.
/// Only async-signal-safe calls (endwin() is not): the saved terminal settings, and the escape
/// sequences that leave the alternate screen and show the cursor. No stop frame can be sent
/// from here; the servos' Bus Watchdog, set while armed, stops them when the bus goes quiet.
extern "C" void restore_and_reraise(int sig) {
  if (g_curses_active) {
    static const char kReset[] = "\033[0m\033[?25h\033[?1049l\r\n";
    tcsetattr(STDIN_FILENO, TCSANOW, &g_saved_termios);
    const ssize_t ignored = write(STDOUT_FILENO, kReset, sizeof kReset - 1);
    (void)ignored;
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

/// Seconds since the control loop last finished a tick; 0 before its first.
double loop_silent_s(const ControlLoop& loop) {
  const double beat = loop.heartbeat_s();
  return beat > 0.0 ? std::max(0.0, process_seconds() - beat) : 0.0;
}

/// Owns curses: initialised in the constructor, always ended in the destructor (normal return,
/// exception, or signal-driven quit).
class Screen {
 public:
  explicit Screen(bool want_colour) {
    std::setlocale(LC_ALL, "");
    tcgetattr(STDIN_FILENO, &g_saved_termios);
    initscr();
    g_curses_active = 1;
    for (int sig : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE}) std::signal(sig, restore_and_reraise);
    cbreak();  // Ctrl-C still raises SIGINT: the console stops and restores the terminal
    noecho();
    keypad(stdscr, TRUE);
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
  }
  ~Screen() {
    endwin();
    g_curses_active = 0;
  }
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;

  bool colour() const { return colour_; }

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

Command action(ActionId id, std::string_view text = {}) {
  Command c;
  c.action = id;
  c.set_text(text);
  return c;
}

/// Everything the UI thread does with one key press.
class KeyHandler {
 public:
  KeyHandler(ControlLoop& loop, const ConsoleInfo& info, const Keymap& keymap, UiState& ui)
      : loop_(loop), info_(info), keymap_(keymap), ui_(ui) {}

  void handle(int key, const LoopSnapshot& snapshot) {
    const std::string chord = chord_of(key);
    const Binding* binding = chord.empty() ? nullptr : keymap_.find(chord);
    if (binding == nullptr) {
      // Unbound keys close an overlay, so the operator is never stuck in one.
      if (ui_.overlay != Overlay::None && (chord == "esc" || chord == "enter"))
        close_overlay(chord);
      return;
    }
    const Command& c = binding->command;
    // The stop comes first, in every overlay: an atomic flag, never a queued message.
    if (c.action == ActionId::MotionEstop) {
      loop_.request_estop();
      return;
    }
    if (ui_.overlay == Overlay::Help) {
      // Any key closes the help; quit also quits.
      ui_.overlay = Overlay::None;
      if (c.action == ActionId::AppQuit) loop_.submit(c);
      return;
    }
    if (ui_.overlay == Overlay::GaitPicker && picker_key(c, snapshot)) return;
    if (is_ui_action(c.action)) {
      ui_action(c.action, snapshot);
      return;
    }
    loop_.submit(c);
  }

 private:
  void close_overlay(const std::string& chord) {
    if (ui_.overlay == Overlay::GaitPicker && chord == "enter") choose_picked();
    ui_.overlay = Overlay::None;
  }

  void choose_picked() {
    if (ui_.picker_cursor < info_.gaits.size()) {
      loop_.submit(action(ActionId::GaitSelect, info_.gaits[ui_.picker_cursor]->name));
    }
  }

  /// In the gait picker the parameter keys move its cursor and start picks.
  bool picker_key(const Command& c, const LoopSnapshot& snapshot) {
    const std::size_t count = info_.gaits.size();
    switch (c.action) {
      case ActionId::UiParamNext:
      case ActionId::GaitNext:
        ui_.picker_cursor = count == 0 ? 0 : (ui_.picker_cursor + 1) % count;
        return true;
      case ActionId::UiParamPrev:
      case ActionId::GaitPrev:
        ui_.picker_cursor = count == 0 ? 0 : (ui_.picker_cursor + count - 1) % count;
        return true;
      case ActionId::UiGaitPicker:
        ui_.overlay = Overlay::None;
        return true;
      case ActionId::MotionStart:
        choose_picked();
        ui_.overlay = Overlay::None;
        return false;  // and start it
      default:
        (void)snapshot;
        return false;
    }
  }

  void ui_action(ActionId id, const LoopSnapshot& snapshot) {
    const std::vector<std::string>& paths = info_.param_paths[snapshot.gait];
    switch (id) {
      case ActionId::UiHelp:
        ui_.overlay = Overlay::Help;
        break;
      case ActionId::UiGaitPicker:
        ui_.overlay = Overlay::GaitPicker;
        ui_.picker_cursor = snapshot.gait;
        break;
      case ActionId::UiParamNext:
        if (!paths.empty()) ui_.param_cursor = (ui_.param_cursor + 1) % paths.size();
        break;
      case ActionId::UiParamPrev:
        if (!paths.empty()) ui_.param_cursor = (ui_.param_cursor + paths.size() - 1) % paths.size();
        break;
      case ActionId::UiParamIncrease:
      case ActionId::UiParamDecrease:
        if (ui_.param_cursor < paths.size()) {
          Command c = action(
              id == ActionId::UiParamIncrease ? ActionId::GaitIncrease : ActionId::GaitDecrease,
              paths[ui_.param_cursor]);
          loop_.submit(c);
        }
        break;
      case ActionId::UiScrollUp:
        ui_.table_scroll = ui_.table_scroll > 4 ? ui_.table_scroll - 4 : 0;
        break;
      case ActionId::UiScrollDown: {
        const std::size_t modules = snapshot.goal_deg.size();
        ui_.table_scroll = std::min(ui_.table_scroll + 4, modules > 0 ? modules - 1 : 0);
        break;
      }
      default:
        break;
    }
  }

  ControlLoop& loop_;
  const ConsoleInfo& info_;
  const Keymap& keymap_;
  UiState& ui_;
};

}  // namespace

int run_console(ControlLoop& loop, ConsoleInfo info, const Keymap& keymap,
                const std::atomic<bool>& keep_going, ConsoleHooks hooks) {
  (void)hooks;  // gait.save lands with the console's key handling (issue 9)
  const char* no_color = std::getenv("NO_COLOR");
  const bool want_colour = no_color == nullptr || no_color[0] == '\0';
  std::setlocale(LC_ALL, "");
  const char* codeset = nl_langinfo(CODESET);
  // Box drawing and block characters need a UTF-8 terminal; anything else gets plain ASCII.
  info.ascii = info.ascii || codeset == nullptr || std::strcmp(codeset, "UTF-8") != 0;

  std::thread control([&] { loop.run(keep_going); });
  int status = 0;
  try {
    Screen screen(want_colour);
    UiState ui;
    ui.color = screen.colour();
    ServoHistory history(info.robot != nullptr ? info.robot->module_count() : 0);
    LogBook log;  // every event of the run, from the loop's event queue
    KeyHandler keys(loop, info, keymap, ui);
    auto snapshots = &loop.snapshots();
    auto next_frame = std::chrono::steady_clock::now();
    bool dirty = true;
    while (keep_going.load(std::memory_order_acquire) && !loop.quit_requested()) {
      const auto now = std::chrono::steady_clock::now();
      // Rounded up: rounding down would poll without waiting through the last millisecond of
      // every frame, a busy loop.
      const auto wait = next_frame > now
                            ? std::chrono::ceil<std::chrono::milliseconds>(next_frame - now)
                            : std::chrono::milliseconds(0);
      const int key = screen.key(wait);
      if (key == KEY_RESIZE) {
        dirty = true;  // ncurses handles SIGWINCH itself; we only redraw at the new size
      } else if (key != ERR) {
        keys.handle(key, snapshots->front());
        dirty = true;
      }
      if (std::chrono::steady_clock::now() < next_frame && !dirty) continue;
      // A loop that stops ticking publishes nothing: the UI notices by itself.
      const bool stalled = loop_silent_s(loop) > kStalledAfterS;
      if (stalled || stalled != (ui.loop_silent_s > kStalledAfterS)) dirty = true;
      while (const std::optional<ControlEvent> e = loop.pop_event()) {
        log.add(*e);
        dirty = true;
      }
      if (snapshots->refresh()) {
        history.add(snapshots->front());
        dirty = true;
      }
      if (!dirty) {
        next_frame = std::chrono::steady_clock::now() + kFrame;
        continue;
      }
      int w = 0, h = 0;
      screen.size(w, h);
      ui.loop_silent_s = loop_silent_s(loop);
      const LoopSnapshot& shown = snapshots->front();
      screen.draw(render_console(info, shown, history, log, ui, w, h));
      dirty = false;
      const bool moving =
          shown.state == MotionState::Running || shown.state == MotionState::Stopping;
      next_frame = std::chrono::steady_clock::now() + (moving ? kFrame : kIdleFrame);
    }
  } catch (...) {
    loop.request_quit();
    control.join();
    throw;
  }
  loop.request_quit();
  control.join();
  return status;
}

}  // namespace snake
