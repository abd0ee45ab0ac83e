// What a sequence asks of a robot, found before it runs: stretched moves, keyframe angles beyond
// the limits or not finite, gait phases whose gait fails its own check; and its keyframe poses.
#include <cmath>
#include <limits>

#include "sequence_plan.hpp"
#include "snake/gait/preflight.hpp"
#include "snake/gait/sequence_player.hpp"

namespace snake {
namespace {

/// One value per parameter: `params` where given, the file's value for the rest.
std::vector<double> param_values(const SequenceSpec& spec, std::span<const double> params) {
  std::vector<double> values;
  for (std::size_t i = 0; i < spec.params.size(); ++i) {
    values.push_back(i < params.size() ? params[i] : spec.params[i].value);
  }
  return values;
}

}  // namespace

SequencePreflight preflight_sequence(const SequenceSpec& spec, const RobotModel& robot,
                                     std::span<const double> params) {
  SequencePreflight report;
  detail::SequencePlan plan(robot, spec);
  plan.plan(param_values(spec, params));
  for (std::size_t p = 0; p < spec.phases.size(); ++p) {
    const SequencePhase& ph = spec.phases[p];
    if (ph.is_gait()) {
      if (!ph.gait || !preflight(*ph.gait, robot).ok()) report.gait_phases_failing.push_back(p);
      continue;
    }
    for (std::size_t k = 0; k < ph.keyframes.size(); ++k) {
      if (plan.stretched(p, k)) {
        report.stretched.push_back(
            {p, k, ph.keyframes[k].move_s, plan.move_s(p, k), plan.stretch_module(p, k)});
      }
      const std::span<const double> raw = plan.raw(p, k);
      for (std::size_t j = 0; j < raw.size(); ++j) {
        const ModuleSpec& m = robot.modules[j];
        if (!std::isfinite(raw[j])) {
          report.not_finite.push_back({p, k, j});
        } else if (raw[j] < m.min_deg) {
          report.limits.push_back({p, k, j, raw[j], m.min_deg});
        } else if (raw[j] > m.max_deg) {
          report.limits.push_back({p, k, j, raw[j], m.max_deg});
        }
      }
    }
  }
  // The looping move back into the first keyframe uses that keyframe's move_s.
  if (plan.loop_stretched() && !spec.phases.empty() && !spec.phases.front().is_gait()) {
    report.stretched.push_back({0, 0, spec.phases.front().keyframes.front().move_s,
                                plan.loop_move_s(), plan.loop_stretch_module()});
  }
  report.planned_s = plan.total_s();
  report.peak_joint_speed_deg_s = plan.peak_speed_deg_s();
  return report;
}

std::vector<KeyframePose> keyframe_poses(const SequenceSpec& spec, std::span<const double> params) {
  const std::vector<double> values = param_values(spec, params);
  std::vector<KeyframePose> poses;
  for (std::size_t p = 0; p < spec.phases.size(); ++p) {
    const SequencePhase& ph = spec.phases[p];
    for (std::size_t k = 0; k < ph.keyframes.size(); ++k) {
      KeyframePose pose{p, k, {}};
      for (const Expression& e : ph.keyframes[k].angles_deg) {
        const double v = e.evaluate(values);
        pose.angles_deg.push_back(std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN());
      }
      poses.push_back(std::move(pose));
    }
  }
  return poses;
}

}  // namespace snake
