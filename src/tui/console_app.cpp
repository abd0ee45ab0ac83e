// The live console's UI loop: the control loop runs on its own thread; this one turns the
// terminal's keys into commands (the key handler) and draws the newest snapshot at most 30 times
// a second. Nothing here can stall the control loop.

#include "snake/tui/console_app.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <thread>

#include "snake/core/process_clock.hpp"
#include "snake/tui/key_handler.hpp"
#include "terminal.hpp"

namespace snake {
namespace {

/// Seconds since the control loop last finished a tick; 0 before its first.
double loop_silent_s(const ControlLoop& loop) {
  const double beat = loop.heartbeat_s();
  return beat > 0.0 ? std::max(0.0, process_seconds() - beat) : 0.0;
}

}  // namespace

bool colour_wanted() {
  const char* no_color = std::getenv("NO_COLOR");
  return no_color == nullptr || no_color[0] == '\0';
}

int run_console(ControlLoop& loop, ConsoleInfo info, const Keymap& keymap,
                const std::atomic<bool>& keep_going, ConsoleHooks hooks) {
  std::thread control([&] { loop.run(keep_going); });
  int status = 0;
  try {
    Terminal terminal(colour_wanted());
    info.ascii = info.ascii || !terminal.draws_unicode();
    UiState ui;
    ui.color = terminal.colour();
    ServoHistory history(info.robot != nullptr ? info.robot->module_count() : 0);
    LogBook log;  // every event of the run, from the loop's event queue
    KeyOutput out{[&loop](const Command& c) { loop.submit(c); }, [&loop] { loop.request_estop(); }};
    ExternalInput* const external = hooks.external;  // the gamepad's hand-over, if any
    std::vector<Command> external_commands;
    KeyHandler keys(std::move(out), info, keymap, ui, log, std::move(hooks));
    auto snapshots = &loop.snapshots();
    auto next_frame = std::chrono::steady_clock::now();
    bool dirty = true;
    while (keep_going.load(std::memory_order_acquire) && !loop.quit_requested()) {
      bool any = false;
      for (const KeyEvent& e : terminal.keys(wait_until(next_frame), any)) {
        if (raise_unbound_interrupt(e, keymap)) continue;
        keys.handle(e, snapshots->front(), process_seconds());
      }
      if (any) dirty = true;
      if (keys.tick(snapshots->front(), process_seconds())) dirty = true;
      if (external != nullptr) {
        external_commands.clear();
        if (external->take(external_commands, ui.gamepad)) {
          for (const Command& c : external_commands) {
            keys.external(c, snapshots->front(), process_seconds());
          }
          dirty = true;
        }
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
      terminal.size(w, h);
      keys.set_screen_rows(h);
      ui.loop_silent_s = loop_silent_s(loop);
      const LoopSnapshot& shown = snapshots->front();
      terminal.draw(render_console(info, shown, history, log, ui, w, h));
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
