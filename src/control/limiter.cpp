// The last line before the servos: joint limits, speed and acceleration bounds on the goals.
#include "snake/control/limiter.hpp"

#include <algorithm>
#include <cmath>

namespace snake {

namespace {

/// The fastest speed from which braking by a_max * dt per tick stops within `distance`: such
/// braking covers v^2 / (2 a) + v dt / 2.
double braking_speed(double distance, double a_max, double dt_s) {
  if (distance <= 0.0) return 0.0;
  return a_max * (std::sqrt(dt_s * dt_s / 4.0 + 2.0 * distance / a_max) - dt_s / 2.0);
}

}  // namespace

Limiter::Limiter(const RobotModel& robot)
    : robot_(robot),
      goal_(robot.module_count()),
      velocity_(robot.module_count()),
      clamps_(robot.module_count()),
      previous_target_(robot.module_count()) {}

void Limiter::reset(std::span<const double> pose_deg) {
  for (std::size_t n = 0; n < goal_.size(); ++n) {
    // Within the joint's limits (a pose read beyond them must not become a goal beyond them),
    // and never a non-finite number: such an entry keeps the previous goal.
    const ModuleSpec& m = robot_.modules[n];
    const double pose = n < pose_deg.size() ? pose_deg[n] : 0.0;
    if (std::isfinite(pose)) goal_[n] = std::clamp(pose, m.min_deg, m.max_deg);
    if (!std::isfinite(goal_[n])) goal_[n] = std::clamp(0.0, m.min_deg, m.max_deg);
    previous_target_[n] = goal_[n];
    velocity_[n] = 0.0;
    clamps_[n] = 0;
  }
  clamp_count_ = 0;
}

void Limiter::step(std::span<const double> target_deg, double dt_s) {
  const double v_max = robot_.max_joint_speed_deg_s;
  const double a_max = robot_.max_joint_accel_deg_s2;
  clamp_count_ = 0;
  nonfinite_count_ = 0;
  if (dt_s <= 0.0) return;
  const std::size_t count = std::min(goal_.size(), target_deg.size());
  for (std::size_t n = 0; n < count; ++n) {
    const ModuleSpec& m = robot_.modules[n];
    std::uint8_t bits = 0;
    // A non-finite target holds the goal where it is, counted: the loop faults on it.
    const bool finite = std::isfinite(target_deg[n]);
    nonfinite_count_ += finite ? 0 : 1;
    double target = finite ? target_deg[n] : goal_[n];
    if (target < m.min_deg || target > m.max_deg) {
      target = std::clamp(target, m.min_deg, m.max_deg);
      bits |= clamp_bits::kPosition;
    }
    const double error = target - goal_[n];
    // The speed that reaches the target this tick, then what the servo may do: its top speed,
    // and no faster than it can still brake from before the target.
    double wanted = error / dt_s;
    const double brake = braking_speed(std::abs(error), a_max, dt_s);
    // A moving target (a gait) carries its own speed: only the approach on top of it must be
    // brakeable. A target that jumped faster than any servo moves is a step: it has no speed to
    // carry, so the full braking rule applies.
    double target_speed = std::abs(target - previous_target_[n]) / dt_s;
    if (target_speed > v_max) target_speed = 0.0;
    previous_target_[n] = target;
    const double allowed = std::min(v_max, target_speed + brake);
    if (std::abs(wanted) > allowed) {
      if (std::abs(wanted) > v_max) bits |= clamp_bits::kSpeed;
      wanted = std::copysign(allowed, wanted);
    }
    const double dv = wanted - velocity_[n];
    double v = wanted;
    // A small tolerance: a gait that slows down to its target is not "clamped".
    if (std::abs(dv) > a_max * dt_s * (1.0 + 1e-9)) {
      v = velocity_[n] + std::copysign(a_max * dt_s, dv);
      bits |= clamp_bits::kAcceleration;
    }
    // Never faster toward a joint limit than the servo can brake before it: a target that
    // reverses while the goal is heading for a limit would otherwise stop it dead there.
    // Planned with 80 % of the bound, so the discrete braking always has the rest in hand.
    v = std::clamp(v, -braking_speed(goal_[n] - m.min_deg, 0.8 * a_max, dt_s),
                   braking_speed(m.max_deg - goal_[n], 0.8 * a_max, dt_s));
    double next = goal_[n] + v * dt_s;
    // A target that moved toward the goal faster than the servo can brake is overshot a little:
    // the acceleration bound wins over reaching the target exactly (a servo must not be jerked).
    goal_[n] = std::clamp(next, m.min_deg, m.max_deg);
    velocity_[n] = v;
    clamps_[n] = bits;
    clamp_count_ += bits != 0 ? 1 : 0;
  }
}

bool Limiter::at_rest(std::span<const double> target_deg, double tolerance_deg,
                      double tolerance_deg_s) const {
  const std::size_t count = std::min(goal_.size(), target_deg.size());
  for (std::size_t n = 0; n < count; ++n) {
    const ModuleSpec& m = robot_.modules[n];
    const double target = std::clamp(target_deg[n], m.min_deg, m.max_deg);
    if (std::abs(target - goal_[n]) > tolerance_deg) return false;
    if (std::abs(velocity_[n]) > tolerance_deg_s) return false;
  }
  return true;
}

}  // namespace snake
