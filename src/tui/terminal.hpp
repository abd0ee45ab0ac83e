// The terminal as the console loops see it: keys in, text canvases out, curses hidden behind it
// (terminal.cpp is the only code that includes curses.h).
#pragma once

#include <chrono>
#include <memory>
#include <vector>

#include "snake/input/keymap.hpp"
#include "snake/input/kitty_keys.hpp"
#include "snake/view/text_canvas.hpp"

namespace snake {

/// At most ~30 redraws a second while something moves.
inline constexpr auto kFrame = std::chrono::milliseconds(33);
/// With nothing moving, the screen changes slowly (a clock, a temperature): 10 redraws a second
/// keep it current and keep an idle console cheap.
inline constexpr auto kIdleFrame = std::chrono::milliseconds(100);

/// Owns curses from construction to destruction (normal return, exception, or signal-driven
/// quit): the terminal is restored in every case, also on a crash signal.
class Terminal {
 public:
  /// Asks the terminal whether it speaks the kitty keyboard protocol (before curses starts),
  /// then starts curses. `want_colour` false: no colour whatever the terminal has.
  explicit Terminal(bool want_colour);
  ~Terminal();
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;

  bool colour() const;
  /// Whether box drawing and block characters show: a UTF-8 locale and a terminal that draws them.
  bool draws_unicode() const;

  /// Waits up to `timeout` for the terminal; the key events it sent (none on a timeout). `any`
  /// is set when anything arrived (a resize too).
  std::vector<KeyEvent> keys(std::chrono::milliseconds timeout, bool& any);
  void size(int& w, int& h) const;
  /// Copies `canvas` to the terminal: only the cells that changed since the last draw.
  void draw(const TextCanvas& canvas);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// With the kitty protocol ctrl+c is a key, not SIGINT: when the keymap does not bind it, it
/// still interrupts. True when `key` was such an interrupt (SIGINT has been raised).
bool raise_unbound_interrupt(const KeyEvent& key, const Keymap& keymap);

/// The wait until `next_frame`, rounded up: rounding down would poll without waiting through
/// the last millisecond of every frame, a busy loop.
std::chrono::milliseconds wait_until(std::chrono::steady_clock::time_point next_frame);

}  // namespace snake
