// --play-recording: a recording checked against the robot and made the run's replay source.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "session.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::app {

/// A recording that may be played on the robot (issue 14), ready for the loop.
struct PlayedRecording {
  std::string name;         ///< the motion source's name, "replay:FILE.csv"
  std::string description;  ///< the rows and times it plays
  /// Seconds playing it takes from motion.start: the blend into its first pose, then the run.
  double length_s = 0.0;
  MoreSources sources;             ///< makes the replay for a loop (a copy of the one checked)
  std::vector<std::string> notes;  ///< how the file was read (an older layout), for the log
};

/// Reads the recording at `path` and checks it against `robot` (make_recording_motion). Nothing,
/// with the reason printed to stderr, when it cannot be read or played on this robot.
std::optional<PlayedRecording> load_played_recording(const std::string& path,
                                                     const RobotModel& robot);

/// --list-gaits' line for it.
void print_played_recording(const PlayedRecording& played);

}  // namespace snake::app
