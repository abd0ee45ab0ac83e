// Setpoint generation: blends, holds and homing on top of any motion source.
#include "snake/control/setpoints.hpp"

#include <algorithm>

namespace snake {
namespace {

double smoothstep(double a) {
  a = std::clamp(a, 0.0, 1.0);
  return a * a * (3.0 - 2.0 * a);
}

}  // namespace

Setpoints::Setpoints(std::size_t modules)
    : from_(modules, 0.0), hold_(modules, 0.0), target_(modules, 0.0) {}

void Setpoints::hold(std::span<const double> pose_deg) {
  const std::size_t n = std::min(pose_deg.size(), hold_.size());
  std::copy_n(pose_deg.begin(), n, hold_.begin());
  std::copy(hold_.begin(), hold_.end(), target_.begin());
  blend_duration_s_ = 0.0;
  homing_ = false;
}

void Setpoints::blend_from(std::span<const double> from_deg, double duration_s, bool home) {
  const std::size_t n = std::min(from_deg.size(), from_.size());
  std::copy_n(from_deg.begin(), n, from_.begin());
  blend_elapsed_s_ = 0.0;
  blend_duration_s_ = std::max(duration_s, 1e-3);
  homing_ = home;
}

std::span<const double> Setpoints::compute(MotionSource* source, bool moving, double scale,
                                           const MotionStep& step) {
  reached_home_ = false;
  if (moving && scale <= 0.0) {
    // A stop's ramp is over: the source and the blend are frozen, so the target stays exactly
    // where it is (a derating factor still sliding must not move a stopped robot).
    return target_;
  }
  if (moving && source != nullptr) {
    MotionStep source_step = step;
    source_step.blending_in = blend_duration_s_ > 0.0 && !homing_;
    source->step(source_step, target_);
  } else if (homing_) {
    std::fill(target_.begin(), target_.end(), 0.0);
  } else {
    std::copy(hold_.begin(), hold_.end(), target_.begin());
  }
  if (blend_duration_s_ > 0.0) {
    // Homing blends in wall time; a blend into a moving source progresses with the source, so
    // that stopping mid-blend leaves the pose where it is.
    blend_elapsed_s_ += step.wall_dt_s * (moving ? scale : 1.0);
    const double s = smoothstep(blend_elapsed_s_ / blend_duration_s_);
    for (std::size_t n = 0; n < target_.size(); ++n) {
      target_[n] = from_[n] + (target_[n] - from_[n]) * s;
    }
    if (s >= 1.0) {
      blend_duration_s_ = 0.0;
      if (homing_) {
        homing_ = false;
        reached_home_ = true;
        std::fill(hold_.begin(), hold_.end(), 0.0);
      }
    }
  }
  return target_;
}

}  // namespace snake
