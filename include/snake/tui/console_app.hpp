#pragma once

#include <atomic>

#include "snake/control/control_loop.hpp"
#include "snake/input/keymap.hpp"
#include "snake/view/console_view.hpp"

namespace snake {

/// The interactive console: owns the terminal (curses) on the calling thread while the control
/// loop runs on its own. Returns when the operator quits or `keep_going` turns false (a signal);
/// the terminal is restored in every case, also when an exception leaves.
int run_console(ControlLoop& loop, ConsoleInfo info, const Keymap& keymap,
                const std::atomic<bool>& keep_going);

}  // namespace snake
