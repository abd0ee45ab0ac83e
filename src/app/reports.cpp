// What the command line prints besides runs: --check results, diagnostics, lists.
#include "reports.hpp"

#include <fmt/core.h>

#include "sequence_report.hpp"
#include "snake/config/file_check.hpp"
#include "snake/config/gait_loader.hpp"
#include "snake/gait/gait_params.hpp"
#include "snake/gait/preflight.hpp"

namespace snake::app {

void print_diagnostics(const Diagnostics& diags) {
  for (const Diagnostic& d : diags) fmt::print(stderr, "{}\n", format_diagnostic(d));
}

void print_gait_list(const GaitLibrary& library) {
  std::size_t width = 0;
  for (const GaitSpec& g : library.gaits) width = std::max(width, g.name.size());
  for (const SequenceSpec& q : library.sequences) width = std::max(width, q.name.size());
  for (const GaitSpec& g : library.gaits) {
    fmt::print("{:<{}}  {:<7}  {}\n", g.name, width, g.origin, g.description);
  }
  for (const SequenceSpec& q : library.sequences) {
    fmt::print("{:<{}}  {:<7}  [sequence] {}\n", q.name, width, q.origin, q.description);
  }
  // Where they came from, and what a user's file hid: the operator's own gaits win by name.
  for (const GaitFolder& f : library.folders)
    fmt::print("gaits from: {:<7}  {}\n", f.origin, f.path);
  for (const std::string& line : library.overridden) fmt::print("overridden: {}\n", line);
}

bool print_sequence_description(const SequenceSpec& spec, const RobotModel& robot) {
  fmt::print("{} (sequence)\n  {}\n  file: {}\n  transition: {:g} s, {}\n\n", spec.name,
             spec.description, spec.source_path, spec.transition_s,
             spec.loop ? "loops" : "one-shot");
  if (!spec.params.empty()) {
    std::size_t width = 9;
    for (const SequenceParam& p : spec.params) width = std::max(width, p.name.size());
    fmt::print("  {:<{}}  {:>9}  {:>19}  {:>6}\n", "parameter", width, "value", "range", "step");
    for (const SequenceParam& p : spec.params) {
      fmt::print("  {:<{}}  {:>9.3f}  [{:>8g}, {:>8g}]  {:>6g}\n", p.name, width, p.value,
                 p.range.min, p.range.max, p.range.step);
    }
    fmt::print("\n");
  }
  for (std::size_t i = 0; i < spec.phases.size(); ++i) {
    const SequencePhase& p = spec.phases[i];
    std::string what;
    if (p.is_gait()) {
      what = p.end == GaitPhaseEnd::Operator
                 ? fmt::format("gait {} until you press next", p.gait_name)
             : p.end == GaitPhaseEnd::Cycles
                 ? fmt::format("gait {} for {:g} cycles", p.gait_name, p.cycles)
                 : fmt::format("gait {} for {:g} s", p.gait_name, p.duration_s);
    } else {
      what = fmt::format("{} keyframe(s), {}", p.keyframes.size(),
                         p.interpolation == Interpolation::Smooth ? "smooth" : "linear");
    }
    fmt::print("  phase {}: {:<24} {}{}\n", i + 1, p.name, what,
               p.wait || (p.is_gait() && p.end == GaitPhaseEnd::Operator) ? "; waits for you" : "");
  }
  const SequenceCheck check = check_sequence(spec, robot);
  fmt::print("\npre-flight on {} ({} modules), at the parameters' values and range ends:\n",
             robot.name, robot.module_count());
  for (const std::string& e : check.errors) fmt::print("  {}\n", e);
  for (const std::string& n : check.notes) fmt::print("  {}\n", n);
  fmt::print("  result: {}\n", check.ok() ? "ok" : "check the errors above");
  return check.ok();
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
    if (result.diagnostics.empty() && result.kind == FileKind::Sequence) {
      // The loader's checks passed: now what the sequence asks of the robot.
      if (target.robot == nullptr) {
        fmt::print("{}: ok ({}; not checked against a robot)\n", path, file_kind_name(result.kind));
        unchecked = true;
        continue;
      }
      Loaded<SequenceSpec> spec =
          load_sequence_file(path, target.robot->module_count(), target.robot->even_module_axis);
      if (spec.value && target.gaits != nullptr) {
        const Diagnostics d = resolve_sequence_gaits(*spec.value, target.gaits->gaits);
        spec.diagnostics.insert(spec.diagnostics.end(), d.begin(), d.end());
      }
      if (!spec.ok()) {
        print_diagnostics(spec.diagnostics);
        status = 2;
        continue;
      }
      const SequenceCheck check = check_sequence(*spec.value, *target.robot);
      for (const std::string& e : check.errors) fmt::print(stderr, "{}\n", e);
      for (const std::string& n : check.notes) fmt::print("{}\n", n);
      if (check.ok()) {
        fmt::print("{}: ok ({})\n", path, file_kind_name(result.kind));
      } else {
        status = 2;
      }
    } else if (result.diagnostics.empty()) {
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
