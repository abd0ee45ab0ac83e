// The operator's side of a playing sequence: the gates (next, back, pause), where it is (status),
// live parameters, and sampling it whole for the sinusoid fit.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "sequence_player_impl.hpp"

namespace snake {
namespace {

constexpr const char* kNotAtGate = "not at a gate: the phase is still running";
constexpr const char* kPaused = "paused: sequence.pause resumes";
constexpr const char* kDone = "the sequence is done (start it again)";
constexpr const char* kBacking = "stepping back: wait until it arrives";
constexpr const char* kFirst = "at the first keyframe: nothing to step back to";
constexpr const char* kGaitPhase = "a gait phase cannot be stepped back along";
constexpr const char* kGaitBefore = "the phase before is a gait: back cannot retrace it";

}  // namespace

using detail::non_negative;
using Stage = detail::Stage;

std::pair<std::size_t, std::size_t> SequencePlayer::Impl::location() const {
  const bool behind = (stage == Stage::Travel && backing) || (stage == Stage::Wait && at_start);
  if (!behind) return {p, plan.is_gait(p) ? 0 : k};
  if (k > 0) return {p, k - 1};
  return {p - 1, last_keyframe(p - 1)};
}

bool SequencePlayer::Impl::at_move_start() const {
  return (stage == Stage::Wait && at_start) || (stage == Stage::Travel && !backing && u <= 0.0);
}

const char* SequencePlayer::Impl::keyframe_behind(std::size_t& lp, std::size_t& lk) const {
  if (k > 0) {
    lp = p;
    lk = k - 1;
  } else {
    if (p == 0) return kFirst;
    if (plan.is_gait(p - 1)) return kGaitBefore;
    if (plan.keyframe_count(p - 1) == 0) return kFirst;
    lp = p - 1;
    lk = last_keyframe(p - 1);
  }
  if (lk > 0) return nullptr;
  if (lp == 0) return kFirst;
  if (plan.is_gait(lp - 1)) return kGaitBefore;
  if (plan.keyframe_count(lp - 1) == 0) return kFirst;
  return nullptr;
}

const char* SequencePlayer::Impl::back_refusal() const {
  if (stage == Stage::Done) return kDone;
  if (stage == Stage::Travel && backing) return kBacking;
  if (stage == Stage::GaitMove || stage == Stage::GaitRun) return kGaitPhase;
  if (plan.is_gait(p)) return kGaitPhase;  // waiting at a gait phase's end
  if (at_move_start()) {
    std::size_t lp = 0, lk = 0;
    return keyframe_behind(lp, lk);
  }
  // Back along the loaded move, to where it started.
  if (k == 0 && p == 0) return kFirst;
  if (k == 0 && plan.is_gait(p - 1)) return kGaitBefore;
  return nullptr;
}

GateOutcome SequencePlayer::Impl::back() {
  if (const char* why = back_refusal()) return {false, why};
  paused = false;  // stepping back is how a paused operator retreats
  if (at_move_start()) {
    std::size_t lp = 0, lk = 0;
    keyframe_behind(lp, lk);
    load_move(lp, lk, false, -1.0, false);
  } else {
    backing = true;
  }
  stage = Stage::Travel;
  at_start = false;
  return {true, ""};
}

GateOutcome SequencePlayer::Impl::next() {
  if (paused) return {false, kPaused};
  if (stage == Stage::Done) return {false, kDone};
  if (stage == Stage::Travel && backing) return {false, kBacking};
  if (stage == Stage::Wait) {
    if (at_start) {
      if (stale) {
        load_move(p, k, true, -1.0, true);
      } else {
        backing = false;
      }
      stage = Stage::Travel;
      at_start = false;
    } else {
      next_phase();
    }
    return {true, ""};
  }
  if ((stage == Stage::GaitMove || stage == Stage::GaitRun) &&
      phase(p).end == GaitPhaseEnd::Operator) {
    next_phase();
    return {true, ""};
  }
  return {false, kNotAtGate};
}

GateOutcome SequencePlayer::Impl::pause() {
  if (stage == Stage::Done) return {false, kDone};
  paused = !paused;
  return {true, ""};
}

double SequencePlayer::Impl::phase_left() const {
  const auto [lp, lk] = location();
  if (stage == Stage::Done || (stage == Stage::Wait && !at_start)) return 0.0;
  const SequencePhase& ph = phase(lp);
  if (ph.is_gait()) {
    if (ph.end == GaitPhaseEnd::Operator) return -1.0;
    const double move_left = stage == Stage::GaitMove ? move.duration_s - u : 0.0;
    return move_left +
           std::max(plan.gait_run_s(lp) - (stage == Stage::GaitRun ? gait_t : 0.0), 0.0);
  }
  double left = 0.0;
  if (stage == Stage::Travel && !backing) {
    left = move.duration_s - u + non_negative(ph.keyframes[lk].hold_s);
  } else if (stage == Stage::Hold) {
    left = hold_left;
  }
  for (std::size_t i = lk + 1; i < ph.keyframes.size(); ++i) {
    left += plan.move_s(lp, i) + non_negative(ph.keyframes[i].hold_s);
  }
  return left;
}

SequenceStatus SequencePlayer::Impl::status() const {
  SequenceStatus s;
  s.active = true;
  s.phase_count = static_cast<std::uint16_t>(spec.phases.size());
  if (spec.phases.empty()) {
    s.mode = SequenceMode::Done;
    s.progress = 1.0;
    return s;
  }
  const auto [lp, lk] = location();
  const SequencePhase& ph = phase(lp);
  s.mode = stage == Stage::Done                ? SequenceMode::Done
           : paused                            ? SequenceMode::Paused
           : stage == Stage::Wait              ? SequenceMode::Waiting
           : stage == Stage::Travel && backing ? SequenceMode::Backing
           : stage == Stage::Hold              ? SequenceMode::Holding
                                               : SequenceMode::Moving;
  s.phase = static_cast<std::uint16_t>(lp);
  s.keyframe = static_cast<std::uint16_t>(lk);
  s.keyframe_count = static_cast<std::uint16_t>(ph.keyframes.size());
  const std::size_t len = std::min(ph.name.size(), s.phase_name.size() - 1);
  std::memcpy(s.phase_name.data(), ph.name.data(), len);
  s.phase_name[len] = '\0';
  s.gait_phase = ph.is_gait();
  s.phase_left_s = phase_left();
  const double total = plan.total_s();
  if (stage == Stage::Done) {
    s.progress = 1.0;
  } else if (total > 0.0) {
    const double done_in_phase =
        s.phase_left_s < 0.0 ? 0.0 : std::max(plan.phase_s(lp) - s.phase_left_s, 0.0);
    s.progress = std::clamp((plan.phase_start_s(lp) + done_in_phase) / total, 0.0, 1.0);
  }
  s.can_back = back_refusal() == nullptr;
  s.stretched = plan.phase_stretched(lp) || (lp == p && move_stretched);
  return s;
}

bool SequencePlayer::Impl::pass_complete() const {
  if (passes == 0) return false;
  if (passes > 1) return true;
  if (plan.is_gait(0)) return p != 0 || stage != Stage::GaitMove;
  return p != 0 || k != 0 || stage != Stage::Travel;
}

bool SequencePlayer::set_param(std::size_t index, double value) {
  Impl& m = *impl_;
  if (index >= m.targets.size() || !std::isfinite(value)) return false;
  std::copy(m.targets.begin(), m.targets.end(), m.scratch.begin());
  m.scratch[index] = value;
  if (!m.plan.all_finite(m.scratch)) return false;  // asin of 2 somewhere: keep the old target
  m.targets[index] = value;
  const bool at_once = m.paused || m.stage == Stage::Wait || m.stage == Stage::Done ||
                       (m.time == 0.0 && m.passes == 0);
  if (at_once) {
    m.apply_params();
  } else {
    m.pending = true;
  }
  return true;
}

std::vector<std::vector<double>> sample_sequence(const SequenceSpec& spec, const RobotModel& robot,
                                                 double dt_s, double operator_phase_s) {
  std::vector<std::vector<double>> rows;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || spec.phases.empty()) return rows;
  SequencePlayer player(robot, spec);
  SequencePlayer::Impl& m = *player.impl_;
  std::vector<double> pose(robot.module_count());
  operator_phase_s = non_negative(operator_phase_s);
  // Bounded, whatever the file: twice the planned length (moves out of gait phases are planned
  // from estimates), at most ten thousand seconds' worth of samples or a million.
  const double horizon_s = 2.0 * (m.plan.total_s() + m.plan.loop_move_s() +
                                  operator_phase_s * static_cast<double>(spec.phases.size())) +
                           10.0;
  const std::size_t cap =
      std::min<std::size_t>(1000000, static_cast<std::size_t>(std::min(horizon_s, 1e4) / dt_s) + 2);
  player.step(0.0, Orientation::Upright, 1.0, pose);
  rows.push_back(pose);
  while (rows.size() < cap && !player.finished() && !m.pass_complete()) {
    if (m.stage == Stage::Wait) player.gate(SequenceGate::Next);
    if (m.stage == Stage::GaitRun && m.phase(m.p).end == GaitPhaseEnd::Operator &&
        m.gait_t >= operator_phase_s - 1e-9) {
      player.gate(SequenceGate::Next);
    }
    player.step(dt_s, Orientation::Upright, 1.0, pose);
    rows.push_back(pose);
  }
  return rows;
}

}  // namespace snake
