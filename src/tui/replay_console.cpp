// The replay console's UI loop: the same screen as the live console, driven by a recording
// (ReplaySession) instead of the control loop. No control thread, no bus: nothing is sent to any
// servo.

#include <chrono>

#include "snake/tui/console_app.hpp"
#include "snake/tui/key_handler.hpp"
#include "snake/tui/replay_session.hpp"
#include "terminal.hpp"

namespace snake {

int run_replay_console(ReplaySession& session, ConsoleInfo info, const Keymap& keymap,
                       const std::atomic<bool>& keep_going) {
  using Clock = std::chrono::steady_clock;
  Terminal terminal(colour_wanted());
  info.ascii = info.ascii || !terminal.draws_unicode();
  UiState ui;
  ui.color = terminal.colour();
  session.describe(ui.replay);
  ServoHistory history(info.robot != nullptr ? info.robot->module_count() : 0);
  LogBook log;
  KeyOutput out{[&session](const Command& c) { session.command(c); },
                [&session] { session.stop(); }};
  KeyHandler keys(std::move(out), info, keymap, ui, log);
  auto last = Clock::now();
  auto next_frame = last;
  bool dirty = true;
  const auto seconds = [](Clock::time_point t) {
    return std::chrono::duration<double>(t.time_since_epoch()).count();
  };
  while (keep_going.load(std::memory_order_acquire) && !session.quit_requested()) {
    bool any = false;
    for (const KeyEvent& e : terminal.keys(wait_until(next_frame), any)) {
      if (raise_unbound_interrupt(e, keymap)) continue;
      keys.handle(e, session.snapshot(), seconds(Clock::now()));
      session.describe(ui.replay);  // a key may have moved it: the next key sees where it is
    }
    if (any) dirty = true;
    const auto now = Clock::now();
    if (keys.tick(session.snapshot(), seconds(now))) dirty = true;
    if (now < next_frame && !dirty) continue;
    const double dt = std::chrono::duration<double>(now - last).count();
    last = now;
    if (session.update(dt, history, log)) dirty = true;
    session.describe(ui.replay);
    if (ui.replay.playing) dirty = true;  // the time bar moves between rows too
    if (!dirty) {
      next_frame = Clock::now() + kIdleFrame;
      continue;
    }
    int w = 0, h = 0;
    terminal.size(w, h);
    keys.set_screen_rows(h);
    terminal.draw(render_console(info, session.snapshot(), history, log, ui, w, h));
    dirty = false;
    next_frame = Clock::now() + (ui.replay.playing ? kFrame : kIdleFrame);
  }
  return 0;
}

}  // namespace snake
