// The differentiable gait as a motion source: integrated phases, edits ramped by their effect.
#include "snake/control/gait_motion.hpp"

#include <algorithm>
#include <cmath>

#include "snake/gait/edit_rate.hpp"

namespace snake {

GaitMotion::GaitMotion(const RobotModel& robot, GaitSpec spec)
    : robot_(robot),
      file_(std::move(spec)),
      working_(file_),
      sampler_(robot),
      frame_(robot.module_count()) {
  params_ = gait_params(working_);
  for (const ParamRef& p : params_) {
    targets_.push_back(*p.value);
    file_values_.push_back(*p.value);
  }
  phase_.reset(working_);
}

void GaitMotion::restart() {
  for (std::size_t i = 0; i < params_.size(); ++i) {
    *params_[i].value = targets_[i];
  }
  time_s_ = 0.0;
  phase_.reset(working_);
}

MotionParam GaitMotion::param(std::size_t i) const {
  return MotionParam{params_[i].path, *params_[i].value, targets_[i], params_[i].range};
}

void GaitMotion::param_values(std::span<double> values, std::span<double> targets) const {
  const std::size_t n = std::min({params_.size(), values.size(), targets.size()});
  for (std::size_t i = 0; i < n; ++i) {
    values[i] = *params_[i].value;
    targets[i] = targets_[i];
  }
}

std::size_t GaitMotion::find_param(std::string_view path) const {
  std::size_t i = 0;
  while (i < params_.size() && params_[i].path != path) ++i;
  return i;
}

void GaitMotion::set_param_target(std::size_t i, double value) {
  if (i < targets_.size() && std::isfinite(value)) {
    targets_[i] = clamp_to_range(value, params_[i].range);
    ramping_ = true;
  }
}

double GaitMotion::peak_joint_speed_deg_s() const {
  return snake::peak_joint_speed_deg_s(working_, robot_);
}

void GaitMotion::step(const MotionStep& step, std::span<double> out_deg) {
  // Live edits first: each parameter moves toward its target no faster than its own effect on
  // the joints allows, so a spatial-frequency edit (which moves the tail most) ramps slower
  // than an offset edit. Edits under way at once share the budget: together they stay in it.
  std::size_t ramping = 0;
  if (ramping_) {
    for (std::size_t i = 0; i < params_.size(); ++i) ramping += targets_[i] != *params_[i].value;
  }
  ramping_ = ramping != 0;
  // The gait's own peak speed costs a pass over its waves: only while an edit ramps.
  const double budget = ramping == 0 ? 0.0
                                     : edit_budget_deg_s(step, peak_joint_speed_deg_s()) /
                                           static_cast<double>(ramping);
  for (std::size_t i = 0; ramping_ && i < params_.size(); ++i) {
    double& v = *params_[i].value;
    const double gap = targets_[i] - v;
    if (gap == 0.0) continue;
    const double rate = max_edit_rate(working_, params_[i].path, robot_, budget);
    const double max_step = std::isfinite(rate) && rate > 0.0 ? rate * step.wall_dt_s : 0.0;
    v += std::clamp(gap, -max_step, max_step);
  }
  // Then the waves travel at the frequencies now in effect.
  phase_.advance(working_, step.source_dt_s);
  time_s_ += step.source_dt_s;
  sampler_.sample(working_, phase_, step.orientation, frame_, step.amplitude_factor);
  const std::size_t n = std::min(out_deg.size(), frame_.raw_deg.size());
  // The raw equation: joint limits, speeds and accelerations are the limiter's job.
  std::copy_n(frame_.raw_deg.begin(), n, out_deg.begin());
}

}  // namespace snake
