// What the command line prints besides runs: --check results, diagnostics, lists.
#include "reports.hpp"

#include <fmt/core.h>

#include "snake/config/file_check.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/preflight.hpp"

namespace snake::app {

void print_diagnostics(const Diagnostics& diags) {
  for (const Diagnostic& d : diags) fmt::print(stderr, "{}\n", format_diagnostic(d));
}

void print_gait_list(const GaitLibrary& library) {
  std::size_t width = 0;
  for (const GaitSpec& g : library.gaits) width = std::max(width, g.name.size());
  for (const GaitSpec& g : library.gaits) {
    fmt::print("{:<{}}  {}\n", g.name, width, g.description);
  }
}

void print_gait_description(GaitSpec gait, const RobotModel& robot) {
  fmt::print("{}\n  {}\n  file: {}\n  transition: {:g} s\n\n", gait.name, gait.description,
             gait.source_path, gait.transition_s);
  const std::vector<ParamRef> params = gait_params(gait);
  std::size_t width = 9;
  for (const ParamRef& p : params) width = std::max(width, p.path.size());
  fmt::print("  {:<{}}  {:>9}  {:>19}  {:>6}\n", "parameter", width, "value", "range", "step");
  for (const ParamRef& p : params) {
    fmt::print("  {:<{}}  {:>9.3f}  [{:>8g}, {:>8g}]  {:>6g}\n", p.path, width, *p.value,
               p.range.min, p.range.max, p.range.step);
  }

  const PreflightReport report = preflight(gait, robot);
  fmt::print("\npre-flight on {} ({} modules):\n", robot.name, robot.module_count());
  if (report.cycle_s > 0.0) {
    fmt::print("  one cycle: {:.3f} s, {} samples\n", report.cycle_s, report.samples);
  } else {
    fmt::print("  static pose (no temporal frequency)\n");
  }
  fmt::print("  peak joint speed: {:.1f} deg/s (module {}) against the robot's {:.1f} deg/s: {}\n",
             report.peak_speed_deg_s, report.peak_speed_module, report.max_joint_speed_deg_s,
             report.speed_ok() ? "ok" : "TOO FAST");
  if (report.clamped.empty()) {
    fmt::print("  joint limits: never reached\n");
  } else {
    for (const auto& c : report.clamped) {
      fmt::print(
          "  joint limits: module {} clamped {:.0f}% of the cycle (asks {:.1f} deg, limit "
          "{:.1f} deg)\n",
          c.module, c.fraction_clamped * 100.0, c.worst_raw_deg, c.limit_deg);
    }
  }
  fmt::print("  result: {}\n", report.ok() ? "ok" : "check the warnings above");
}

int check_files(const std::vector<std::string>& paths, const RunTarget& target) {
  int status = 0;
  bool unchecked = false;
  for (const std::string& path : paths) {
    const FileCheck result = check_file(path, target);
    if (result.kind == FileKind::Script || result.kind == FileKind::Keymap) {
      unchecked = unchecked || target.gaits == nullptr || target.robot == nullptr;
    }
    if (result.diagnostics.empty()) {
      fmt::print("{}: ok ({})\n", path, file_kind_name(result.kind));
    } else {
      print_diagnostics(result.diagnostics);
      status = 2;
    }
  }
  if (unchecked) {
    // Say so rather than call a script fine that names gaits or servos nothing could check.
    fmt::print(stderr,
               "snake-console: note: {} did not load, so scripts and keymaps were not checked "
               "against it (--check it to see why)\n",
               target.gaits == nullptr ? "the gait folder (--gaits)" : "the robot (--robot)");
  }
  return status;
}

}  // namespace snake::app
