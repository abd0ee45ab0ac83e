#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "snake/control/control_loop.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/input/keymap.hpp"
#include "snake/view/console_view.hpp"

namespace snake {

/// What saving a tuned gait did.
struct GaitSaveResult {
  enum class Status { Saved, Exists, Failed };
  Status status = Status::Failed;
  std::string path;                  ///< the file written (or found, for Exists)
  std::string message;               ///< for the log: what went wrong, or what was saved
  std::vector<std::string> changes;  ///< "lateral.amplitude_deg 30 -> 35"
};

/// What saving a taught sequence did.
struct SequenceSaveResult {
  enum class Status { Saved, Exists, Failed };
  Status status = Status::Failed;
  std::string path;     ///< the file written (or found, for Exists)
  std::string message;  ///< for the log: what went wrong, or what was saved
};

/// Commands and status from an input device with a thread of its own (the gamepad), handed to
/// the console: the ui.* actions and servo actions without an id (they need the console's state:
/// cursors, overlays, the selected servo) and the device's status for the screen. One producer
/// thread; the UI thread takes. The mutex is held only to copy.
class ExternalInput {
 public:
  /// Producer thread: a command for the console to carry out as if its key was pressed.
  void post(const Command& command);
  /// Producer thread: the device's newest status (pads, which leads, warnings).
  void set_status(const GamepadStatus& status);
  /// UI thread: appends the posted commands to `commands`, and copies the status into `status`
  /// when a newer one was set. True when anything was taken.
  bool take(std::vector<Command>& commands, GamepadStatus& status);

 private:
  std::mutex mutex_;
  std::vector<Command> pending_;
  GamepadStatus status_;
  bool status_fresh_ = false;
};

/// What the console asks of the program around it, for work that is not the screen's: the app
/// wires these to the config module (the console links no file-format library).
struct ConsoleHooks {
  /// gait.save: writes gait `gait` (the loop's index) with the parameter `values` in effect (in
  /// its param_paths order) as NAME-tuned.toml in its folder; Exists without `overwrite`.
  std::function<GaitSaveResult(std::size_t gait, std::span<const double> values, bool overwrite)>
      save_gait;
  /// Teach-in's playback: runs `spec` (a taught one-shot sequence) at clock speed `speed` (< 1:
  /// slowly), blending into it from where the robot is. "" when it starts, else why not (the
  /// console shows it).
  std::function<std::string(SequenceSpec spec, double speed)> play_sequence;
  /// Teach-in's save: writes `spec` as a sequence file (SPEC.name.toml in the gait folder) that
  /// loads cleanly; Exists without `overwrite` when that file is there.
  std::function<SequenceSaveResult(const SequenceSpec&, bool overwrite)> save_sequence;
  /// Another input device's commands and status (null: keyboard only).
  ExternalInput* external = nullptr;
};

/// The interactive console: owns the terminal (curses) on the calling thread while the control
/// loop runs on its own. Returns when the operator quits or `keep_going` turns false (a signal);
/// the terminal is restored in every case, also when an exception leaves.
int run_console(ControlLoop& loop, ConsoleInfo info, const Keymap& keymap,
                const std::atomic<bool>& keep_going, ConsoleHooks hooks = {});

class ReplaySession;

/// The console driven by a recording (`--replay`): the same views, the status bar says REPLAY,
/// the replay.* keys move through it (see ReplaySession), motion keys are refused with a notice,
/// the stop key pauses. Returns when the operator quits or `keep_going` turns false; the
/// terminal is restored in every case.
int run_replay_console(ReplaySession& session, ConsoleInfo info, const Keymap& keymap,
                       const std::atomic<bool>& keep_going);

/// False when NO_COLOR is set (https://no-color.org): the console then draws without colour.
bool colour_wanted();

}  // namespace snake
