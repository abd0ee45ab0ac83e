// Test driver for gait_save.tests.sh: saves a tuned gait as the console's gait.save does.
// Usage: gait_save_driver GAIT_FILE [--overwrite] PATH=VALUE...
// Exit status: 0 saved, 1 the file exists, 2 failed (the message on stdout either way).
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "snake/config/gait_loader.hpp"
#include "snake/config/gait_writer.hpp"

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const snake::Loaded<snake::GaitSpec> gait = snake::load_gait_file(argv[1]);
  if (!gait.ok()) {
    for (const snake::Diagnostic& d : gait.diagnostics) {
      std::printf("%s\n", snake::format_diagnostic(d).c_str());
    }
    return 2;
  }
  bool overwrite = false;
  std::vector<std::string> paths;
  std::vector<double> values;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--overwrite") {
      overwrite = true;
      continue;
    }
    const auto eq = arg.find('=');
    if (eq == std::string::npos) return 2;
    paths.push_back(arg.substr(0, eq));
    values.push_back(std::strtod(arg.c_str() + eq + 1, nullptr));
  }
  const snake::SaveGaitOutcome out = snake::save_tuned_gait(*gait.value, paths, values, overwrite);
  std::printf("%s\n", out.message.c_str());
  for (const std::string& c : out.changes) std::printf("  %s\n", c.c_str());
  switch (out.status) {
    case snake::SaveGaitOutcome::Status::Saved:
      return 0;
    case snake::SaveGaitOutcome::Status::Exists:
      return 1;
    case snake::SaveGaitOutcome::Status::Failed:
      break;
  }
  return 2;
}
