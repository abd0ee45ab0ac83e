// The pre-flight of a keyframe sequence: the plan at the parameters' values and range ends, and
// the statics of its supported keyframes.
#include "sequence_report.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <span>

#include "snake/gait/sequence_player.hpp"
#include "snake/kinematics/statics.hpp"

namespace snake::app {
namespace {

/// The parameter sets checked: the file's values, then each parameter at its min and its max.
std::vector<std::pair<std::string, std::vector<double>>> parameter_cases(const SequenceSpec& spec) {
  std::vector<double> values;
  for (const SequenceParam& p : spec.params) values.push_back(p.value);
  std::vector<std::pair<std::string, std::vector<double>>> cases{{"", values}};
  for (std::size_t i = 0; i < spec.params.size(); ++i) {
    for (const double end : {spec.params[i].range.min, spec.params[i].range.max}) {
      if (end == values[i]) continue;
      std::vector<double> v = values;
      v[i] = end;
      cases.emplace_back(fmt::format(" at {} = {:g}", spec.params[i].name, end), std::move(v));
    }
  }
  return cases;
}

/// "path:line:col: LEVEL: keyframe 'name' of phase 'phase'": a finding about one keyframe,
/// located like the loader's diagnostics.
std::string about_keyframe(const SequenceSpec& spec, std::size_t phase, std::size_t keyframe,
                           const char* level) {
  const SequencePhase& p = spec.phases[phase];
  const Keyframe& k = p.keyframes[keyframe];
  const std::string label = k.name.empty() ? fmt::format("{}", keyframe + 1) : "'" + k.name + "'";
  return fmt::format("{}:{}:{}: {}: keyframe {} of phase '{}'", spec.source_path, k.where.line,
                     k.where.column, level, label, p.name);
}

/// A centre of mass this close outside its base still stands: a body lying straight balances on
/// its line of contacts (and on the width of its modules, which the statics leave out).
constexpr double kBalanceToleranceM = 0.002;

}  // namespace

SequenceCheck check_sequence(const SequenceSpec& spec, const RobotModel& robot) {
  SequenceCheck out;
  if (spec.module_count != robot.module_count()) {
    out.errors.push_back(fmt::format("{}: error: its keyframes are for {} modules, {} has {}",
                                     spec.source_path, spec.module_count, robot.name,
                                     robot.module_count()));
    return out;
  }
  std::size_t unchecked = 0;
  for (const auto& [where, values] : parameter_cases(spec)) {
    const SequencePreflight plan = preflight_sequence(spec, robot, values);
    for (const KeyframeNaN& n : plan.not_finite) {
      out.errors.push_back(fmt::format("{}: module {} has no finite angle{}",
                                       about_keyframe(spec, n.phase, n.keyframe, "error"), n.module,
                                       where));
    }
    for (const KeyframeLimit& l : plan.limits) {
      out.errors.push_back(fmt::format("{}: module {} asks {:.1f} deg beyond its limit {:.1f}{}",
                                       about_keyframe(spec, l.phase, l.keyframe, "error"), l.module,
                                       l.angle_deg, l.limit_deg, where));
    }
    for (const std::size_t g : plan.gait_phases_failing) {
      out.errors.push_back(
          fmt::format("{}: phase '{}': its gait '{}' fails its own pre-flight "
                      "(snake-console --describe-gait {}){}",
                      spec.source_path, spec.phases[g].name, spec.phases[g].gait_name,
                      spec.phases[g].gait_name, where));
    }
    for (const StretchedMove& m : plan.stretched) {
      out.notes.push_back(fmt::format(
          "{}: the move takes {:.2f} s, not {:.2f} s: module {} needs that at {:.0f} deg/s{}",
          about_keyframe(spec, m.phase, m.keyframe, "note"), m.needed_s, m.asked_s, m.module,
          robot.max_joint_speed_deg_s, where));
    }
    for (const KeyframePose& pose : keyframe_poses(spec, values)) {
      const Keyframe& k = spec.phases[pose.phase].keyframes[pose.keyframe];
      if (k.base_modules.empty()) {
        unchecked += where.empty();
        continue;
      }
      if (std::any_of(pose.angles_deg.begin(), pose.angles_deg.end(),
                      [](double a) { return !std::isfinite(a); })) {
        continue;  // said above
      }
      const PoseStatics st = pose_statics(robot, pose.angles_deg, k.base_modules);
      if (st.margin_m < -kBalanceToleranceM) {
        out.errors.push_back(fmt::format(
            "{}: the centre of mass is {:.0f} mm outside the support of its base (modules {}..{}): "
            "it would tip{}",
            about_keyframe(spec, pose.phase, pose.keyframe, "error"), -st.margin_m * 1e3,
            k.base_modules.front(), k.base_modules.back(), where));
      }
    }
  }
  if (unchecked != 0) {
    out.notes.push_back(
        fmt::format("{}: {} keyframe(s) declare no base: their balance is not checked",
                    spec.source_path, unchecked));
  }
  return out;
}

}  // namespace snake::app
