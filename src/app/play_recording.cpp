// --play-recording: a recording checked against the robot and made the run's replay source.
#include "play_recording.hpp"

#include <fmt/core.h>

#include <memory>

#include "snake/replay/recording.hpp"
#include "snake/replay/replay_motion.hpp"

namespace snake::app {

std::optional<PlayedRecording> load_played_recording(const std::string& path,
                                                     const RobotModel& robot) {
  std::string error;
  const std::optional<Recording> recording = read_recording(path, error);
  if (!recording) {
    fmt::print(stderr, "snake-console: error: --play-recording: {}\n", error);
    return std::nullopt;
  }
  std::shared_ptr<const RecordingMotion> checked = make_recording_motion(*recording, robot, error);
  if (!checked) {
    const bool other_robot = recording->modules != robot.module_count();
    fmt::print(stderr, "snake-console: error: --play-recording: {}{}\n", error,
               other_robot && !recording->robot_file.empty()
                   ? fmt::format(" (it was recorded on {}: give that robot with --robot)",
                                 recording->robot_file)
                   : "");
    return std::nullopt;
  }
  PlayedRecording played;
  played.name = checked->name();
  played.description = checked->description();
  played.length_s = checked->transition_s() + checked->duration_s();
  for (const std::string& note : recording->notes) played.notes.push_back(path + ": " + note);
  played.sources.descriptions.push_back(checked->description());
  // Each loop gets its own copy: a source's time is its loop's.
  played.sources.make = [checked] {
    std::vector<std::unique_ptr<MotionSource>> sources;
    sources.push_back(std::make_unique<RecordingMotion>(*checked));
    return sources;
  };
  return played;
}

void print_played_recording(const PlayedRecording& played) {
  fmt::print("{}  [replay] {}\n", played.name, played.description);
}

}  // namespace snake::app
