// What every run shares: the recorder set-up and the opening commands.
#include "session.hpp"

#include <fmt/core.h>

namespace snake::app {

std::unique_ptr<Recorder> attach_recorder(ControlLoop& loop, std::size_t modules,
                                          const std::optional<std::string>& path) {
  RecorderConfig rc;
  rc.path = path.value_or("");
  rc.modules = modules;
  for (std::size_t g = 0; g < loop.gaits().size(); ++g) {
    rc.gait_names.push_back(loop.gaits()[g].name);
    rc.source_kinds.emplace_back(loop.core().source(g).kind());
    rc.param_names.push_back(loop.param_paths(g));
  }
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
