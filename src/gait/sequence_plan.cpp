// A sequence's plan: keyframe poses at some parameter values, tangents, and moves stretched so
// that no joint is asked to go faster than the robot can.
#include "sequence_plan.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "snake/gait/edit_rate.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/preflight.hpp"
#include "snake/gait/wave_phase.hpp"

namespace snake::detail {
namespace {

double non_negative(double x) {
  return std::isfinite(x) && x > 0.0 ? x : 0.0;
}

/// The fastest speed of one joint of a Hermite move over `d` degrees in `t` seconds with end
/// velocities `va`, `vb`. Its velocity is a quadratic in s = time / t: the peak is at an end or at
/// the vertex.
double hermite_peak(double d, double va, double vb, double t) {
  if (!(t > 0.0)) return d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  const double r = d / t;
  const double a = -6.0 * r + 3.0 * va + 3.0 * vb;
  const double b = 6.0 * r - 4.0 * va - 2.0 * vb;
  const double c = va;
  double peak = std::max(std::abs(c), std::abs(a + b + c));
  if (a != 0.0) {
    const double s = -b / (2.0 * a);
    if (s > 0.0 && s < 1.0) peak = std::max(peak, std::abs((a * s + b) * s + c));
  }
  return peak;
}

double joint_peak(const Move& m, std::size_t j, double t) {
  const double d = m.to[j] - m.from[j];
  if (m.linear) {
    if (!(t > 0.0)) return d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return std::abs(d) / t;
  }
  return hermite_peak(d, m.v_from[j], m.v_to[j], t);
}

/// The largest acceleration of a Hermite move (deg/s^2): it is linear in time, so at an end.
double hermite_peak_accel(double d, double va, double vb, double t) {
  if (!(t > 0.0)) return d == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
  const double a0 = (6.0 * d / t - 4.0 * va - 2.0 * vb) / t;
  const double a1 = (-6.0 * d / t + 2.0 * va + 4.0 * vb) / t;
  return std::max(std::abs(a0), std::abs(a1));
}

/// Whether joint j of `m` stays within both limits over `t` seconds. A linear move's
/// acceleration is its corners' (a velocity step, the choice of who wrote it): only its speed
/// counts.
bool joint_fits(const Move& m, std::size_t j, double t, double limit, double accel_limit) {
  if (joint_peak(m, j, t) > limit * (1.0 + 1e-12)) return false;
  if (m.linear) return true;
  return hermite_peak_accel(m.to[j] - m.from[j], m.v_from[j], m.v_to[j], t) <=
         accel_limit * (1.0 + 1e-12);
}

/// The shortest time >= asked for joint j. Beyond the zero-velocity Hermite's own need (1.5 d / v
/// for the speed, sqrt(6 d / a) for the acceleration) peak speed and acceleration only fall as
/// the move is stretched (with end velocities within the limit), so a bisection finds it and
/// every longer time is fine too: the slowest joint's time suits all.
double fit_joint(const Move& m, std::size_t j, double asked, double limit, double accel_limit) {
  const double d = std::abs(m.to[j] - m.from[j]);
  if (m.linear) return std::max(asked, d / limit);
  const double lo_start =
      std::max({asked, 1.5 * d / limit,
                std::isfinite(accel_limit) ? std::sqrt(6.0 * d / accel_limit) : 0.0});
  if (joint_fits(m, j, lo_start, limit, accel_limit)) return lo_start;
  double lo = lo_start;
  double hi = std::max(lo_start, 1e-3);
  bool found = false;
  for (int i = 0; i < 64 && !found; ++i) {
    hi *= 2.0;
    found = joint_fits(m, j, hi, limit, accel_limit);
    if (!found) lo = hi;
  }
  if (!found) return hi;  // unreachable with end velocities within the limit
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (joint_fits(m, j, mid, limit, accel_limit)) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

}  // namespace

double move_speed_limit(const RobotModel& robot) {
  const double v = robot.max_joint_speed_deg_s;
  return kSpeedMargin * (std::isfinite(v) && v > 1e-3 ? v : 1e-3);
}

void move_pose(const Move& m, double t, std::span<double> out) {
  const std::size_t n = std::min(out.size(), m.to.size());
  const double dur = m.duration_s;
  if (!(dur > 0.0) || !(t < dur)) {
    for (std::size_t j = 0; j < n; ++j) out[j] = m.to[j];
    return;
  }
  const double s = t > 0.0 ? t / dur : 0.0;
  if (m.linear) {
    for (std::size_t j = 0; j < n; ++j) out[j] = m.from[j] + (m.to[j] - m.from[j]) * s;
    return;
  }
  const double s2 = s * s;
  const double s3 = s2 * s;
  const double h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
  const double h10 = s3 - 2.0 * s2 + s;
  const double h01 = -2.0 * s3 + 3.0 * s2;
  const double h11 = s3 - s2;
  for (std::size_t j = 0; j < n; ++j) {
    out[j] = h00 * m.from[j] + h10 * dur * m.v_from[j] + h01 * m.to[j] + h11 * dur * m.v_to[j];
  }
}

double move_velocity(const Move& m, std::size_t j, double t) {
  const double dur = m.duration_s;
  if (!(dur > 0.0) || j >= m.to.size()) return 0.0;
  const double s = std::clamp(t / dur, 0.0, 1.0);
  const double r = (m.to[j] - m.from[j]) / dur;
  if (m.linear) return r;
  return r * (6.0 * s - 6.0 * s * s) + m.v_from[j] * (3.0 * s * s - 4.0 * s + 1.0) +
         m.v_to[j] * (3.0 * s * s - 2.0 * s);
}

double move_peak_speed(const Move& m) {
  double peak = 0.0;
  for (std::size_t j = 0; j < m.to.size(); ++j) {
    peak = std::max(peak, joint_peak(m, j, m.duration_s));
  }
  return peak;
}

double move_accel_limit(const RobotModel& robot) {
  const double a = robot.max_joint_accel_deg_s2;
  return kSpeedMargin * (std::isfinite(a) && a > 1e-3 ? a : 1e-3);
}

MoveFit fit_move(const Move& m, double asked_s, double limit, double accel_limit) {
  const double asked = non_negative(asked_s);
  MoveFit fit{asked, 0};
  for (std::size_t j = 0; j < m.to.size(); ++j) {
    const double t = fit_joint(m, j, asked, limit, accel_limit);
    if (t > fit.duration_s) {
      fit.duration_s = t;
      fit.module = j;
    }
  }
  return fit;
}

SequencePlan::SequencePlan(const RobotModel& robot, const SequenceSpec& spec)
    : robot_(robot),
      spec_(spec),
      modules_(robot.module_count()),
      limit_(move_speed_limit(robot)),
      accel_limit_(move_accel_limit(robot)) {
  const std::size_t phases = spec.phases.size();
  std::size_t keyframes = 0;
  for (const SequencePhase& ph : spec.phases) {
    first_.push_back(keyframes);
    keyframes += ph.keyframes.size();
  }
  first_.push_back(keyframes);
  raw_.assign(keyframes * modules_, 0.0);
  pose_.assign(keyframes * modules_, 0.0);
  tangent_.assign(keyframes * modules_, 0.0);
  move_s_.assign(keyframes, 0.0);
  base_s_.assign(keyframes, 0.0);
  peak_.assign(keyframes, 0.0);
  stretch_module_.assign(keyframes, 0);
  phase_stretched_.assign(phases, 0);
  gait_start_.assign(phases * modules_, 0.0);
  gait_end_.assign(phases * modules_, 0.0);
  gait_run_s_.assign(phases, 0.0);
  gait_move_s_.assign(phases, 0.0);
  gait_peak_.assign(phases, 0.0);
  gait_own_peak_.assign(phases, 0.0);
  phase_s_.assign(phases, 0.0);
  phase_start_s_.assign(phases, 0.0);
  scratch_ = Move(modules_);

  // The gaits do not depend on the parameters: their start and end poses are found once.
  const GaitSampler sampler(robot_);
  GaitFrame frame(modules_);
  WavePhase wave;
  for (std::size_t p = 0; p < phases; ++p) {
    const SequencePhase& ph = spec.phases[p];
    double* start = gait_start_.data() + p * modules_;
    double* end = gait_end_.data() + p * modules_;
    for (std::size_t j = 0; j < modules_; ++j) {
      start[j] = end[j] = std::clamp(0.0, robot.modules[j].min_deg, robot.modules[j].max_deg);
    }
    if (!ph.is_gait() || !ph.gait) continue;  // unresolved: the player holds a straight pose
    const GaitSpec& gait = *ph.gait;
    gait_run_s_[p] = ph.end == GaitPhaseEnd::Time     ? non_negative(ph.duration_s)
                     : ph.end == GaitPhaseEnd::Cycles ? non_negative(ph.cycles * gait_cycle_s(gait))
                                                      : 0.0;
    gait_own_peak_[p] = peak_joint_speed_deg_s(gait, robot_);
    wave.reset(gait, 0.0);
    sampler.sample(gait, wave, Orientation::Upright, frame);
    std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), start);
    wave.reset(gait, gait_run_s_[p]);
    sampler.sample(gait, wave, Orientation::Upright, frame);
    std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), end);
  }
  std::vector<double> values;
  for (const SequenceParam& prm : spec.params) values.push_back(prm.value);
  plan(values);
}

std::span<const double> SequencePlan::pose(std::size_t p, std::size_t k) const {
  return {pose_.data() + index(p, k) * modules_, modules_};
}
std::span<const double> SequencePlan::tangent(std::size_t p, std::size_t k) const {
  return {tangent_.data() + index(p, k) * modules_, modules_};
}
std::span<const double> SequencePlan::raw(std::size_t p, std::size_t k) const {
  return {raw_.data() + index(p, k) * modules_, modules_};
}
std::span<const double> SequencePlan::gait_start_pose(std::size_t p) const {
  return {gait_start_.data() + p * modules_, modules_};
}
std::span<const double> SequencePlan::end_pose(std::size_t p) const {
  // A keyframe phase without keyframes (the loader refuses them) ends where a straight body is.
  if (is_gait(p) || keyframe_count(p) == 0) return {gait_end_.data() + p * modules_, modules_};
  return pose(p, keyframe_count(p) - 1);
}

bool SequencePlan::stretched(std::size_t p, std::size_t k) const {
  if (p == 0 && k == 0) return false;
  const double asked = non_negative(spec_.phases[p].keyframes[k].move_s);
  return move_s_[index(p, k)] > asked + 1e-9;
}

bool SequencePlan::loop_stretched() const {
  if (!spec_.loop || spec_.phases.empty()) return false;
  const SequencePhase& first = spec_.phases.front();
  if (!first.is_gait() && first.keyframes.empty()) return false;
  const double asked = first.is_gait() ? (first.gait ? non_negative(first.gait->transition_s) : 0.0)
                                       : non_negative(first.keyframes.front().move_s);
  return loop_move_s_ > asked + 1e-9;
}

bool SequencePlan::all_finite(std::span<const double> params) const {
  for (const SequencePhase& ph : spec_.phases) {
    for (const Keyframe& kf : ph.keyframes) {
      for (std::size_t j = 0; j < modules_ && j < kf.angles_deg.size(); ++j) {
        if (!std::isfinite(kf.angles_deg[j].evaluate(params))) return false;
      }
    }
  }
  return true;
}

void SequencePlan::plan(std::span<const double> params) {
  const std::size_t phases = spec_.phases.size();
  // Poses first: a phase's moves need the pose the phase before ends at.
  for (std::size_t p = 0; p < phases; ++p) {
    const SequencePhase& ph = spec_.phases[p];
    for (std::size_t k = 0; k < ph.keyframes.size(); ++k) {
      const Keyframe& kf = ph.keyframes[k];
      const std::size_t g = index(p, k);
      for (std::size_t j = 0; j < modules_; ++j) {
        const ModuleSpec& m = robot_.modules[j];
        const double value = j < kf.angles_deg.size() ? kf.angles_deg[j].evaluate(params) : 0.0;
        raw_[g * modules_ + j] =
            std::isfinite(value) ? value : std::numeric_limits<double>::quiet_NaN();
        const double fallback = g > 0 ? pose_[(g - 1) * modules_ + j] : 0.0;
        pose_[g * modules_ + j] =
            std::clamp(std::isfinite(value) ? value : fallback, m.min_deg, m.max_deg);
      }
    }
  }
  for (std::size_t p = 0; p < phases; ++p) plan_phase_moves(p);

  loop_move_s_ = 0.0;
  peak_speed_ = 0.0;
  const bool loops = spec_.loop && phases > 0 &&
                     (spec_.phases.front().is_gait() || !spec_.phases.front().keyframes.empty());
  if (loops) {
    const SequencePhase& first = spec_.phases.front();
    const std::span<const double> from = end_pose(phases - 1);
    const std::span<const double> to = first.is_gait() ? gait_start_pose(0) : pose(0, 0);
    std::copy(from.begin(), from.end(), scratch_.from.begin());
    std::copy(to.begin(), to.end(), scratch_.to.begin());
    std::fill(scratch_.v_from.begin(), scratch_.v_from.end(), 0.0);
    std::fill(scratch_.v_to.begin(), scratch_.v_to.end(), 0.0);
    scratch_.linear = !first.is_gait() && first.interpolation == Interpolation::Linear;
    const double asked = first.is_gait() ? (first.gait ? first.gait->transition_s : 0.0)
                                         : first.keyframes.front().move_s;
    const MoveFit fit = fit_move(scratch_, asked, limit_, accel_limit_);
    loop_move_s_ = fit.duration_s;
    loop_stretch_module_ = fit.module;
    scratch_.duration_s = fit.duration_s;
    peak_speed_ = move_peak_speed(scratch_);
  }
  total_s_ = 0.0;
  for (std::size_t p = 0; p < phases; ++p) {
    phase_start_s_[p] = total_s_;
    total_s_ += phase_s_[p];
    for (std::size_t k = 0; k < keyframe_count(p); ++k) {
      peak_speed_ = std::max(peak_speed_, peak_[index(p, k)]);
    }
    peak_speed_ = std::max(peak_speed_, gait_peak_[p]);
  }
}

void SequencePlan::plan_phase_moves(std::size_t p) {
  const SequencePhase& ph = spec_.phases[p];
  Move& m = scratch_;
  const std::span<const double> entry = p > 0 ? end_pose(p - 1) : std::span<const double>{};
  phase_stretched_[p] = 0;
  if (ph.is_gait()) {
    gait_move_s_[p] = 0.0;
    gait_peak_[p] = gait_own_peak_[p];
    if (p > 0) {
      const std::span<const double> to = gait_start_pose(p);
      std::copy(entry.begin(), entry.end(), m.from.begin());
      std::copy(to.begin(), to.end(), m.to.begin());
      std::fill(m.v_from.begin(), m.v_from.end(), 0.0);
      std::fill(m.v_to.begin(), m.v_to.end(), 0.0);
      m.linear = false;
      const double asked = ph.gait ? ph.gait->transition_s : 0.0;
      const MoveFit fit = fit_move(m, asked, limit_, accel_limit_);
      gait_move_s_[p] = fit.duration_s;
      m.duration_s = fit.duration_s;
      gait_peak_[p] = std::max(gait_own_peak_[p], move_peak_speed(m));
    }
    phase_s_[p] = gait_move_s_[p] + gait_run_s_[p];
    return;
  }
  const std::size_t count = ph.keyframes.size();
  const bool linear = ph.interpolation == Interpolation::Linear;
  auto start_of = [&](std::size_t k) { return k > 0 ? pose(p, k - 1) : entry; };
  // The time each move needs with the joints at rest at both ends: the tangents are worked out
  // from these, so that a pass-through keyframe's velocity is at most its moves' mean speed.
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t g = index(p, k);
    if (p == 0 && k == 0) {
      base_s_[g] = 0.0;
      continue;
    }
    const std::span<const double> from = start_of(k);
    const std::span<const double> to = pose(p, k);
    double d = 0.0;
    for (std::size_t j = 0; j < modules_; ++j) d = std::max(d, std::abs(to[j] - from[j]));
    base_s_[g] = std::max(non_negative(ph.keyframes[k].move_s), (linear ? 1.0 : 1.5) * d / limit_);
  }
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t g = index(p, k);
    double* tan = tangent_.data() + g * modules_;
    const bool pass_through = !linear && k > 0 && k + 1 < count &&
                              !(non_negative(ph.keyframes[k].hold_s) > 0.0) && base_s_[g] > 0.0 &&
                              base_s_[g + 1] > 0.0;
    for (std::size_t j = 0; j < modules_; ++j) {
      tan[j] = 0.0;
      if (!pass_through) continue;
      const double s0 = (pose_[g * modules_ + j] - pose_[(g - 1) * modules_ + j]) / base_s_[g];
      const double s1 = (pose_[(g + 1) * modules_ + j] - pose_[g * modules_ + j]) / base_s_[g + 1];
      // Harmonic mean where the joint keeps its direction (monotone: no overshoot past either
      // keyframe), 0 where it reverses.
      if (s0 * s1 > 0.0) tan[j] = std::clamp(2.0 * s0 * s1 / (s0 + s1), -limit_, limit_);
    }
  }
  double total = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t g = index(p, k);
    const double hold = non_negative(ph.keyframes[k].hold_s);
    if (p == 0 && k == 0) {
      move_s_[g] = 0.0;
      peak_[g] = 0.0;
      stretch_module_[g] = 0;
      total += hold;
      continue;
    }
    const std::span<const double> from = start_of(k);
    const std::span<const double> to = pose(p, k);
    std::copy(from.begin(), from.end(), m.from.begin());
    std::copy(to.begin(), to.end(), m.to.begin());
    const std::span<const double> tan_to = tangent(p, k);
    std::copy(tan_to.begin(), tan_to.end(), m.v_to.begin());
    if (k > 0) {
      const std::span<const double> tan_from = tangent(p, k - 1);
      std::copy(tan_from.begin(), tan_from.end(), m.v_from.begin());
    } else {
      std::fill(m.v_from.begin(), m.v_from.end(), 0.0);
    }
    m.linear = linear;
    // Each joint's own need is at least its at-rest need, so the file's time is asked here and
    // the joint that sets the time is the one reported.
    const MoveFit fit = fit_move(m, ph.keyframes[k].move_s, limit_, accel_limit_);
    move_s_[g] = fit.duration_s;
    m.duration_s = fit.duration_s;
    peak_[g] = move_peak_speed(m);
    stretch_module_[g] = fit.module;
    if (stretched(p, k)) phase_stretched_[p] = 1;
    total += fit.duration_s + hold;
  }
  phase_s_[p] = total;
}

}  // namespace snake::detail
