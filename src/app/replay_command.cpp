// --replay: loads the recording, builds the console's view of it, runs the replay console.
#include "replay_command.hpp"

#include <fmt/core.h>
#include <unistd.h>

#include <filesystem>

#include "console_run.hpp"
#include "reports.hpp"
#include "snake/config/keymap_loader.hpp"
#include "snake/tui/console_app.hpp"
#include "snake/tui/replay_session.hpp"

namespace snake::app {

int run_replay(const Options& o, const RobotModel& robot, const GaitLibrary& library,
               const std::atomic<bool>& keep_going) {
  std::string error;
  const std::optional<Recording> recording = read_recording(*o.replay, error);
  if (!recording) {
    fmt::print(stderr, "{}\n", error);
    return 2;
  }
  if (recording->modules != robot.module_count()) {
    fmt::print(
        stderr,
        "snake-console: error: {} has {} modules, the robot {} has {}: give the "
        "recording's robot with --robot{}\n",
        *o.replay, recording->modules, robot.name, robot.module_count(),
        recording->robot_file.empty() ? "" : fmt::format(" (it was {})", recording->robot_file));
    return 2;
  }
  for (const std::string& note : recording->notes) {
    fmt::print(stderr, "snake-console: note: {}: {}\n", *o.replay, note);
  }
  if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
    fmt::print(stderr, "snake-console: error: the replay console needs a terminal\n");
    return 2;
  }
  const Loaded<Keymap> keymap = load_keymap_file(o.keymap);  // located by settle_options()
  if (!keymap.ok()) {
    print_diagnostics(keymap.diagnostics);
    return 2;
  }

  ConsoleInfo info;
  info.robot = &robot;
  info.replay_file = std::filesystem::path(*o.replay).filename().string();
  info.sources = replay_sources(*recording, library.gaits, library.sequences);
  info.bus = "replay of " + *o.replay;
  // A recording with the body's place on the ground was a dry run.
  info.dry_run = recording->world;
  info.target_rate_hz = o.rate_hz;
  describe_keys(info, *keymap.value);

  ReplaySession session(*recording);
  return run_replay_console(session, std::move(info), *keymap.value, keep_going);
}

}  // namespace snake::app
