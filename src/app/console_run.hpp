// The interactive run (the console in a terminal).
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "session.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/recording_metadata.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/input/keymap.hpp"
#include "snake/view/console_view.hpp"

namespace snake::app {

struct ConsoleRunConfig {
  LoopConfig loop;                      ///< rate and watchdog limits
  std::vector<SequenceSpec> sequences;  ///< the library's keyframe sequences (after the gaits)
  std::string gaits_dir;  ///< where the console saves tuned gaits and taught sequences
  Orientation orientation = Orientation::Upright;
  std::optional<std::string> record;
  RecordingMetadata metadata;       ///< for the recordings' sidecar JSON
  std::optional<std::string> gait;  ///< preselected
  std::vector<TimedCommand> script;
  std::vector<std::string> warnings;  ///< start-up findings for the log
  std::string port;                   ///< --port, empty for the dry run (the header names it)
  bool joystick = true;               ///< false: --no-joystick (SDL is not started)
  std::string controller_db;          ///< --controller-db: SDL game-controller mappings
  MoreSources more_sources;           ///< --play-recording's replay (issue 14)
};

/// The console's keys from the active keymap: the help's list, the footer (the keys needed
/// first; a replay's, when info.replay_file is set), the gamepad's mapping.
void describe_keys(ConsoleInfo& info, const Keymap& keymap);

/// The interactive console: the start-up self-test, then the control loop on its thread and the
/// screen on this one until the operator quits or a signal arrives. Returns the exit status.
int run_interactive(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                    const Keymap& keymap, const ConsoleRunConfig& config,
                    const std::atomic<bool>& keep_going);

}  // namespace snake::app
