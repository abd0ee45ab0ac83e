// --fit: sample a sequence as it would play, fit sines to it, write and report the gait.
#include "fit_command.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "reports.hpp"
#include "snake/config/sequence_writer.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/kinematics/sine_fit.hpp"

namespace snake::app {
namespace {

constexpr double kSampleDt = 0.02;       // 50 samples a second: far above any gait's harmonics
constexpr double kOperatorPhaseS = 5.0;  // how long an operator-ended gait phase is taken to run

}  // namespace

int run_fit(const Options& o, const RobotModel& robot, const GaitLibrary& library) {
  Loaded<SequenceSpec> spec =
      load_sequence_file(*o.fit, robot.module_count(), robot.even_module_axis);
  if (spec.value) {
    const Diagnostics d = resolve_sequence_gaits(*spec.value, library.gaits);
    spec.diagnostics.insert(spec.diagnostics.end(), d.begin(), d.end());
  }
  if (!spec.ok()) {
    print_diagnostics(spec.diagnostics);
    return 2;
  }
  std::error_code ec;
  if (std::filesystem::exists(*o.out, ec)) {
    fmt::print(stderr, "snake-console: error: --out {} exists: not overwritten\n", *o.out);
    return 2;
  }
  const std::vector<std::vector<double>> samples =
      sample_sequence(*spec.value, robot, kSampleDt, kOperatorPhaseS);
  if (samples.size() < 4) {
    fmt::print(stderr, "snake-console: error: {}: too short to fit ({} samples)\n", *o.fit,
               samples.size());
    return 2;
  }
  SineFitOptions options;
  options.components = static_cast<std::size_t>(o.harmonics);
  SineFit fit = fit_sines(robot, samples, kSampleDt, options);
  const std::filesystem::path out_path(*o.out);
  fit.gait.name = out_path.stem().string();
  fit.gait.description = fmt::format("fitted to {} by snake-console --fit ({} sines per axis)",
                                     spec.value->name, fit.components);
  const std::string text = gait_file_text(fit.gait);
  const Loaded<GaitSpec> back = load_gait_text(text, *o.out);
  if (!back.ok()) {
    // A writer bug, never the operator's: say so rather than write a file that does not load.
    fmt::print(stderr, "snake-console: error: the fitted gait does not load back:\n");
    print_diagnostics(back.diagnostics);
    return 1;
  }
  {
    std::ofstream file(*o.out, std::ios::binary | std::ios::trunc);
    file << text;
    file.close();
    if (!file) {
      fmt::print(stderr, "snake-console: error: cannot write {}\n", *o.out);
      return 1;
    }
  }
  fmt::print("{}: {} samples over {:.2f} s fitted with {} sine(s) per axis\n", spec.value->name,
             samples.size(), static_cast<double>(samples.size()) * kSampleDt, fit.components);
  fmt::print("  module  axis      rms error\n");
  for (std::size_t n = 0; n < fit.rms_error_deg.size(); ++n) {
    fmt::print("  {:>6}  {:<8}  {:>7.2f} deg\n", n,
               axis_name(robot.axis_of(n, Orientation::Upright)), fit.rms_error_deg[n]);
  }
  fmt::print("  worst: {:.2f} deg\nwritten: {} (gait '{}')\n", fit.max_rms_error_deg, *o.out,
             fit.gait.name);
  return 0;
}

}  // namespace snake::app
