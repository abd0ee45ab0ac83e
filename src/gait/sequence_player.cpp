// Plays a keyframe sequence: the state machine of moves, holds and gait phases, on the time
// step() is given.
#include <algorithm>
#include <cmath>
#include <utility>

#include "sequence_player_impl.hpp"

namespace snake {

using detail::non_negative;
using Stage = detail::Stage;

SequencePlayer::Impl::Impl(const RobotModel& r, SequenceSpec s)
    : robot(r),
      spec(std::move(s)),
      plan(robot, spec),
      sampler(robot),
      frame(robot.module_count()),
      waves(spec.phases.size()),
      out(robot.module_count(), 0.0),
      move(robot.module_count()),
      n(robot.module_count()) {
  for (const SequenceParam& prm : spec.params) values.push_back(prm.value);
  targets = values;
  scratch = values;
  for (std::size_t i = 0; i < spec.phases.size(); ++i) {
    if (spec.phases[i].gait) waves[i].reset(*spec.phases[i].gait, 0.0);
  }
  for (std::size_t j = 0; j < n; ++j) {
    out[j] = std::clamp(0.0, robot.modules[j].min_deg, robot.modules[j].max_deg);
  }
  start();
}

void SequencePlayer::Impl::start() {
  p = k = 0;
  u = gait_t = hold_left = time = 0.0;
  backing = at_start = paused = stale = move_stretched = false;
  passes = 0;
  if (spec.phases.empty() || (!plan.is_gait(0) && plan.keyframe_count(0) == 0)) {
    stage = Stage::Done;  // nothing to play (the loader refuses such files)
    return;
  }
  if (plan.is_gait(0)) {
    enter_gait_run();
    sample_gait();
    std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), out.begin());
    return;
  }
  // The first keyframe is where the sequence starts: a move of no length into it.
  const std::span<const double> first = plan.pose(0, 0);
  std::copy(first.begin(), first.end(), out.begin());
  load_move(0, 0, true, 0.0, false);
  stage = Stage::Travel;
}

void SequencePlayer::Impl::load_move(std::size_t pp, std::size_t kk, bool forward, double asked,
                                     bool from_rest) {
  p = pp;
  k = kk;
  const SequencePhase& ph = phase(pp);
  const std::span<const double> to = forward ? plan.pose(pp, kk) : std::span<const double>(out);
  const std::span<const double> from =
      forward ? std::span<const double>(out)
              : (kk > 0 ? plan.pose(pp, kk - 1) : plan.end_pose(pp - 1));
  std::copy(from.begin(), from.end(), move.from.begin());
  std::copy(to.begin(), to.end(), move.to.begin());
  if (kk > 0 && !from_rest) {
    const std::span<const double> t0 = plan.tangent(pp, kk - 1);
    std::copy(t0.begin(), t0.end(), move.v_from.begin());
  } else {
    std::fill(move.v_from.begin(), move.v_from.end(), 0.0);
  }
  const std::span<const double> t1 = plan.tangent(pp, kk);
  std::copy(t1.begin(), t1.end(), move.v_to.begin());
  move.linear = ph.interpolation == Interpolation::Linear;
  const double file_s = ph.keyframes[kk].move_s;
  if (asked < 0.0) asked = kk > 0 ? plan.move_s(pp, kk) : file_s;
  const detail::MoveFit fit =
      detail::fit_move(move, asked, plan.limit_deg_s(), plan.accel_limit_deg_s2());
  move.duration_s = (pp == 0 && kk == 0 && passes == 0) ? 0.0 : fit.duration_s;
  move_stretched = move.duration_s > non_negative(file_s) + 1e-9;
  u = forward ? 0.0 : move.duration_s;
  backing = !forward;
  stale = false;
}

void SequencePlayer::Impl::sample_gait() {
  if (const GaitSpec* g = gait_of(p)) {
    sampler.sample(*g, waves[p], orientation, frame, amplitude);
  } else {
    const std::span<const double> straight = plan.gait_start_pose(p);
    std::copy(straight.begin(), straight.end(), frame.desired_deg.begin());
  }
}

void SequencePlayer::Impl::enter_gait_run() {
  stage = Stage::GaitRun;
  gait_t = 0.0;
  if (const GaitSpec* g = gait_of(p)) waves[p].reset(*g, 0.0);
}

void SequencePlayer::Impl::enter_phase(std::size_t np) {
  p = np;
  k = 0;
  if (!plan.is_gait(np)) {
    if (plan.keyframe_count(np) == 0) {  // nothing to play (the loader refuses such files): stop
      stage = Stage::Done;
      return;
    }
    load_move(np, 0, true, -1.0, true);
    stage = Stage::Travel;
    return;
  }
  // A smooth move from the present pose to where the gait starts, at least its transition.
  enter_gait_run();
  sample_gait();
  std::copy(out.begin(), out.end(), move.from.begin());
  std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), move.to.begin());
  std::fill(move.v_from.begin(), move.v_from.end(), 0.0);
  std::fill(move.v_to.begin(), move.v_to.end(), 0.0);
  move.linear = false;
  const double asked = gait_of(np) ? gait_of(np)->transition_s : 0.0;
  move.duration_s =
      detail::fit_move(move, asked, plan.limit_deg_s(), plan.accel_limit_deg_s2()).duration_s;
  move_stretched = false;
  u = 0.0;
  backing = false;
  stale = false;
  stage = Stage::GaitMove;
}

void SequencePlayer::Impl::apply_params() {
  values = targets;
  pending = false;
  plan.plan(values);
  if (time == 0.0 && passes == 0) {
    start();  // not started yet: it starts at the new first keyframe
  } else {
    stale = true;
  }
}

void SequencePlayer::Impl::next_phase() {
  if (pending) apply_params();
  std::size_t np = p + 1;
  if (np >= spec.phases.size()) {
    if (!spec.loop) {
      stage = Stage::Done;
      return;
    }
    np = 0;
    ++passes;
  }
  enter_phase(np);
}

void SequencePlayer::Impl::end_phase() {
  if (phase(p).wait) {
    stage = Stage::Wait;
    at_start = false;
  } else {
    next_phase();
  }
}

void SequencePlayer::Impl::leave_keyframe() {
  if (k + 1 < plan.keyframe_count(p)) {
    load_move(p, k + 1, true, -1.0, false);
    stage = Stage::Travel;
  } else {
    end_phase();
  }
}

void SequencePlayer::Impl::arrive() {
  std::copy(move.to.begin(), move.to.end(), out.begin());  // exactly the keyframe
  const double hold = non_negative(phase(p).keyframes[k].hold_s);
  if (hold > 0.0) {
    stage = Stage::Hold;
    hold_left = hold;
  } else {
    leave_keyframe();
  }
}

double SequencePlayer::Impl::advance(double dt) {
  double used = 0.0;
  for (int transitions = 0; transitions < 64; ++transitions) {
    double left = dt - used;
    switch (stage) {
      case Stage::Travel:
        if (backing) {
          if (u > left) {
            u -= left;
            return dt;
          }
          used += u;
          u = 0.0;
          std::copy(move.from.begin(), move.from.end(), out.begin());
          stage = Stage::Wait;
          at_start = true;
          backing = false;
          return used;
        }
        [[fallthrough]];
      case Stage::GaitMove: {
        const double rest = move.duration_s - u;
        if (rest > left) {
          u += left;
          return dt;
        }
        used += std::max(rest, 0.0);
        u = move.duration_s;
        if (stage == Stage::GaitMove) {
          stage = Stage::GaitRun;
        } else {
          arrive();
        }
        break;
      }
      case Stage::Hold:
        if (hold_left > left) {
          hold_left -= left;
          return dt;
        }
        used += hold_left;
        hold_left = 0.0;
        leave_keyframe();
        break;
      case Stage::GaitRun: {
        const bool by_operator = phase(p).end == GaitPhaseEnd::Operator;
        const double rest = by_operator ? left : std::max(plan.gait_run_s(p) - gait_t, 0.0);
        const double step = std::min(left, rest);
        if (const GaitSpec* g = gait_of(p)) waves[p].advance(*g, step);
        gait_t += step;
        used += step;
        if (by_operator || rest > left) return dt;
        sample_gait();  // its end pose: what a wait holds and the next phase starts from
        std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), out.begin());
        end_phase();
        break;
      }
      case Stage::Wait:
      case Stage::Done:
        return used;
    }
    if (stage == Stage::Wait || stage == Stage::Done) return used;
  }
  return used;  // a chain of moves of no length: the rest of the step goes next tick
}

void SequencePlayer::Impl::output(std::span<double> out_deg) {
  switch (stage) {
    case Stage::Travel:
    case Stage::Hold:
      detail::move_pose(move, u, out);
      break;
    case Stage::GaitMove:
      sample_gait();  // the gait's start as derated and oriented now
      std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), move.to.begin());
      detail::move_pose(move, u, out);
      break;
    case Stage::GaitRun:
      sample_gait();
      std::copy(frame.desired_deg.begin(), frame.desired_deg.end(), out.begin());
      break;
    case Stage::Wait:
    case Stage::Done:
      break;
  }
  for (std::size_t j = 0; j < n && j < out_deg.size(); ++j) {
    const ModuleSpec& m = robot.modules[j];
    // The limits and finiteness once more, whatever the plan: this goes to a servo.
    double v = std::isfinite(out[j]) ? out[j] : std::clamp(0.0, m.min_deg, m.max_deg);
    v = std::clamp(v, m.min_deg, m.max_deg);
    out[j] = v;
    out_deg[j] = v;
  }
  for (std::size_t j = n; j < out_deg.size(); ++j) out_deg[j] = 0.0;
}

void SequencePlayer::Impl::step(double dt) {
  if (!std::isfinite(dt) || dt < 0.0) dt = 0.0;
  if (paused) dt = 0.0;
  if (stage == Stage::Travel && !backing && stale) reload_forward();
  time += advance(dt);
}

void SequencePlayer::Impl::reload_forward() {
  const double left_s = move.duration_s - u;
  load_move(p, k, true, std::max(left_s, 0.0), true);
}

SequencePlayer::SequencePlayer(const RobotModel& robot, SequenceSpec spec)
    : impl_(std::make_unique<Impl>(robot, std::move(spec))) {}
SequencePlayer::~SequencePlayer() = default;
SequencePlayer::SequencePlayer(SequencePlayer&&) noexcept = default;
SequencePlayer& SequencePlayer::operator=(SequencePlayer&&) noexcept = default;

const SequenceSpec& SequencePlayer::spec() const {
  return impl_->spec;
}

void SequencePlayer::restart() {
  if (impl_->pending) {
    impl_->values = impl_->targets;
    impl_->pending = false;
    impl_->plan.plan(impl_->values);
  }
  impl_->start();
}

void SequencePlayer::step(double dt_s, Orientation orientation, double amplitude_factor,
                          std::span<double> out_deg) {
  Impl& m = *impl_;
  m.orientation = orientation;
  m.amplitude = std::isfinite(amplitude_factor) ? std::clamp(amplitude_factor, 0.0, 1.0) : 0.0;
  m.step(dt_s);
  m.output(out_deg);
}

GateOutcome SequencePlayer::gate(SequenceGate gate) {
  switch (gate) {
    case SequenceGate::Next:
      return impl_->next();
    case SequenceGate::Back:
      return impl_->back();
    case SequenceGate::Pause:
      return impl_->pause();
  }
  return {false, "unknown gate"};
}

SequenceStatus SequencePlayer::status() const {
  return impl_->status();
}
bool SequencePlayer::finished() const {
  return impl_->stage == Stage::Done;
}
double SequencePlayer::time_s() const {
  return impl_->time;
}
double SequencePlayer::planned_s() const {
  return impl_->plan.total_s();
}
double SequencePlayer::peak_joint_speed_deg_s() const {
  return impl_->plan.peak_speed_deg_s();
}
std::size_t SequencePlayer::param_count() const {
  return impl_->values.size();
}
double SequencePlayer::param_value(std::size_t index) const {
  return index < impl_->values.size() ? impl_->values[index] : 0.0;
}
double SequencePlayer::param_target(std::size_t index) const {
  return index < impl_->targets.size() ? impl_->targets[index] : 0.0;
}

}  // namespace snake
