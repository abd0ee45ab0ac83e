// What every run shares: the recorder set-up and the opening commands.
#include "session.hpp"

#include <fmt/core.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace snake::app {

namespace {

std::string absolute_path(const std::string& path) {
  if (path.empty()) return path;
  std::error_code ec;
  const std::filesystem::path p = std::filesystem::absolute(path, ec);
  return ec ? path : p.lexically_normal().string();
}

}  // namespace

std::string flight_folder(const std::optional<std::string>& record, const char* xdg_state_home,
                          const char* home) {
  if (record) {
    const std::filesystem::path parent = std::filesystem::path(*record).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
  }
  if (xdg_state_home != nullptr && xdg_state_home[0] == '/') {
    return (std::filesystem::path(xdg_state_home) / "snake-console").string();
  }
  if (home != nullptr && home[0] == '/') {
    return (std::filesystem::path(home) / ".local" / "state" / "snake-console").string();
  }
  return {};
}

RecordingMetadata run_metadata(const std::vector<std::string>& argv, const RobotModel& robot,
                               const std::optional<std::string>& selected_gait) {
  RecordingMetadata m;
  m.command_line = argv;
  m.robot_name = robot.name;
  m.robot_file = absolute_path(robot.source_path);
  m.selected_gait = selected_gait.value_or("");
  m.version = SNAKE_VERSION;
  return m;
}

std::unique_ptr<Recorder> attach_recorder(ControlLoop& loop, std::size_t modules,
                                          const std::optional<std::string>& path,
                                          RecordingMetadata metadata, bool world) {
  RecorderConfig rc;
  rc.path = path.value_or("");
  rc.modules = modules;
  rc.world = world;
  for (std::size_t g = 0; g < loop.source_count(); ++g) {
    rc.gait_names.emplace_back(loop.source_name(g));
    rc.source_kinds.emplace_back(loop.source_kind(g));
    rc.param_names.push_back(loop.param_paths(g));
    const std::string_view file = loop.source_path(g);
    metadata.gait_files.push_back(file.empty() ? std::string() : absolute_path(std::string(file)));
  }
  if (metadata.version.empty()) metadata.version = SNAKE_VERSION;
  metadata.started_utc = iso8601_utc(std::chrono::system_clock::now());
  rc.metadata = std::move(metadata);
  // A recording to a device or a FIFO (/dev/null) has no folder of its own to share.
  std::error_code ec;
  const bool special =
      path && std::filesystem::exists(*path, ec) && !std::filesystem::is_regular_file(*path, ec);
  const std::optional<std::string> beside = special ? std::nullopt : path;
  rc.flight_dir = flight_folder(beside, std::getenv("XDG_STATE_HOME"), std::getenv("HOME"));
  if (rc.flight_dir.empty()) {
    fmt::print(stderr,
               "snake-console: error: no folder for flight records: set XDG_STATE_HOME or HOME, "
               "or record with --record FILE (flight records then go beside it)\n");
    return nullptr;
  }
  // The state folder is made at the first flight record: a run without a fault leaves none.
  rc.create_flight_dir = !beside;
  std::string error;
  std::unique_ptr<Recorder> recorder = Recorder::open(rc, error);
  if (!recorder) {
    fmt::print(stderr, "snake-console: error: {}\n", error);
    return nullptr;
  }
  loop.set_recorder(recorder.get());
  return recorder;
}

Command simple_command(ActionId id, std::string_view text) {
  Command c;
  c.action = id;
  c.set_text(text);
  return c;
}

std::vector<TimedCommand> opening_commands(const std::optional<std::string>& gait,
                                           Orientation orientation,
                                           const std::vector<TimedCommand>& script) {
  std::vector<TimedCommand> steps;
  if (gait) steps.push_back({0.0, simple_command(ActionId::GaitSelect, *gait)});
  if (orientation == Orientation::OnSide) {
    steps.push_back({0.0, simple_command(ActionId::BodySwapAxes)});
  }
  steps.insert(steps.end(), script.begin(), script.end());
  return steps;
}

}  // namespace snake::app
