// A keyframe sequence as a motion source: the loop's clock into the sequence player.
#include "snake/control/sequence_motion.hpp"

#include <algorithm>
#include <cmath>

#include "snake/gait/gait_params.hpp"

namespace snake {

SequenceMotion::SequenceMotion(const RobotModel& robot, SequenceSpec spec)
    : player_(robot, std::move(spec)) {}

void SequenceMotion::step(const MotionStep& step, std::span<double> out_deg) {
  // |dt|, at most wall time: a sequence plays forward at most as fast as planned (the stop
  // ramp and gait.slower still slow it down).
  double dt = std::fabs(step.source_dt_s);
  if (!std::isfinite(dt)) dt = 0.0;
  dt = std::min(dt, std::max(0.0, step.wall_dt_s));
  if (step.blending_in) dt = 0.0;  // the loop brings the body to where the sequence is first
  player_.step(dt, step.orientation, step.amplitude_factor, out_deg);
}

MotionParam SequenceMotion::param(std::size_t i) const {
  const SequenceParam& p = player_.spec().params[i];
  return MotionParam{p.name, player_.param_value(i), player_.param_target(i), p.range};
}

void SequenceMotion::param_values(std::span<double> values, std::span<double> targets) const {
  const std::size_t n = std::min({player_.param_count(), values.size(), targets.size()});
  for (std::size_t i = 0; i < n; ++i) {
    values[i] = player_.param_value(i);
    targets[i] = player_.param_target(i);
  }
}

std::size_t SequenceMotion::find_param(std::string_view path) const {
  const std::vector<SequenceParam>& params = player_.spec().params;
  std::size_t i = 0;
  while (i < params.size() && params[i].name != path) ++i;
  return i;
}

void SequenceMotion::set_param_target(std::size_t i, double value) {
  if (i >= player_.param_count() || !std::isfinite(value)) return;
  // A value at which some keyframe is not finite is refused by the player (the old one stays).
  (void)player_.set_param(i, clamp_to_range(value, player_.spec().params[i].range));
}

double SequenceMotion::phase_deg() const {
  const double p = player_.status().progress;
  return std::isfinite(p) ? std::clamp(p, 0.0, 1.0) * 359.999 : 0.0;
}

}  // namespace snake
