// The run without a terminal UI: a script or a gait for a duration.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "options.hpp"
#include "session.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/control/recording_metadata.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

struct HeadlessRunConfig {
  /// Run length; without it a scripted run ends with its script.
  std::optional<double> duration_s;
  LoopConfig loop;                      ///< rate and watchdog limits
  std::vector<SequenceSpec> sequences;  ///< the library's keyframe sequences (after the gaits)
  bool fast = false;                    ///< skip the real-time sleeps (dry run only)
  Orientation orientation = Orientation::Upright;
  std::optional<std::string> record;  ///< CSV path
  RecordingMetadata metadata;         ///< for the recordings' sidecar JSON
  /// The gait to select first; with no script, it is armed and started at once.
  std::optional<std::string> gait;
  std::vector<TimedCommand> script;
  std::vector<std::string> warnings;  ///< start-up findings for the log
  /// How the run leaves the robot when it ends by itself (its duration or its script is over).
  RunEnd end = RunEnd::Hold;
  MoreSources more_sources;  ///< --play-recording's replay (issue 14)
};

/// Exit status of a run that ended latched in Fault or EStop (the run itself worked).
inline constexpr int kEndedInFault = 3;

/// Runs the control loop with no terminal UI: the start-up self-test, then a script (or, with a
/// gait and no script: arm and start), one tick per control period, every tick recorded. At the
/// end (of the duration, of the script, or app.quit) the gait ramps to rest (motion.stop); then
/// per `config.end` the robot is left holding its last pose with torque on and the servos' Bus
/// Watchdog turned off, so that they keep holding once our frames stop, or it is disarmed. A run
/// that ended latched (Fault, EStop) is left as the stop policy made it. Ends early, with a stop
/// frame per the stop policy, when `keep_going` turns false (a signal). Returns the exit status.
int run_headless(const RobotModel& robot, std::vector<GaitSpec> gaits, ServoBus& bus,
                 const HeadlessRunConfig& config, const std::atomic<bool>& keep_going);

}  // namespace snake::app
