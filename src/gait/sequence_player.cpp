// Plays a keyframe sequence: the state machine of moves, holds, gait phases and operator gates.
#include "snake/gait/sequence_player.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "sequence_plan.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/wave_phase.hpp"

namespace snake {
namespace {

enum class Stage : std::uint8_t {
  Travel,    ///< along `move` toward keyframe (p, k), forward or backing
  Hold,      ///< at keyframe (p, k), its hold time running
  Wait,      ///< at a gate (or where a step back arrived)
  GaitMove,  ///< the move into gait phase p
  GaitRun,   ///< gait phase p running
  Done,
};

double non_negative(double x) {
  return std::isfinite(x) && x > 0.0 ? x : 0.0;
}

constexpr const char* kNotAtGate = "not at a gate: the phase is still running";
constexpr const char* kPaused = "paused: sequence.pause resumes";
constexpr const char* kDone = "the sequence is done (start it again)";
constexpr const char* kBacking = "stepping back: wait until it arrives";
constexpr const char* kFirst = "at the first keyframe: nothing to step back to";
constexpr const char* kGaitPhase = "a gait phase cannot be stepped back along";
constexpr const char* kGaitBefore = "the phase before is a gait: back cannot retrace it";

}  // namespace

struct SequencePlayer::Impl {
  RobotModel robot;
  SequenceSpec spec;
  detail::SequencePlan plan;
  GaitSampler sampler;
  GaitFrame frame;
  std::vector<WavePhase> waves;  ///< per phase, sized for its gait at construction
  std::vector<double> values, targets, scratch;
  std::vector<double> out;  ///< the pose last output (finite, within the limits)
  detail::Move move;
  std::size_t n = 0;

  Stage stage = Stage::Travel;
  std::size_t p = 0, k = 0;
  double u = 0.0;  ///< seconds along `move`
  bool backing = false;
  bool at_start = false;  ///< Wait: where a step back arrived (the start of `move`)
  bool paused = false;
  bool pending = false;  ///< targets wait for a phase boundary
  bool stale = false;    ///< the plan changed after `move` was loaded
  bool move_stretched = false;
  double hold_left = 0.0;
  double gait_t = 0.0;
  double time = 0.0;
  std::size_t passes = 0;  ///< times a looping sequence went back to its first phase
  Orientation orientation = Orientation::Upright;
  double amplitude = 1.0;

  Impl(const RobotModel& r, SequenceSpec s)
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

  const SequencePhase& phase(std::size_t i) const { return spec.phases[i]; }
  std::size_t last_keyframe(std::size_t i) const { return plan.keyframe_count(i) - 1; }

  void start() {
    p = k = 0;
    u = gait_t = hold_left = time = 0.0;
    backing = at_start = paused = stale = move_stretched = false;
    passes = 0;
    if (spec.phases.empty()) {
      stage = Stage::Done;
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

  /// Loads the move into keyframe (pp, kk): forward from the present pose, or backward (from
  /// its planned start to the present pose, entered at its end). `asked` < 0: the plan's time.
  void load_move(std::size_t pp, std::size_t kk, bool forward, double asked, bool from_rest) {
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
    const detail::MoveFit fit = detail::fit_move(move, asked, plan.limit_deg_s());
    move.duration_s = (pp == 0 && kk == 0 && passes == 0) ? 0.0 : fit.duration_s;
    move_stretched = move.duration_s > non_negative(file_s) + 1e-9;
    u = forward ? 0.0 : move.duration_s;
    backing = !forward;
    stale = false;
  }

  const GaitSpec* gait_of(std::size_t i) const { return phase(i).gait ? &*phase(i).gait : nullptr; }

  /// The gait of phase p at its present wave phase into `frame`.
  void sample_gait() {
    if (const GaitSpec* g = gait_of(p)) {
      sampler.sample(*g, waves[p], orientation, frame, amplitude);
    } else {
      const std::span<const double> straight = plan.gait_start_pose(p);
      std::copy(straight.begin(), straight.end(), frame.desired_deg.begin());
    }
  }

  void enter_gait_run() {
    stage = Stage::GaitRun;
    gait_t = 0.0;
    if (const GaitSpec* g = gait_of(p)) waves[p].reset(*g, 0.0);
  }

  void enter_phase(std::size_t np) {
    p = np;
    k = 0;
    if (!plan.is_gait(np)) {
      if (plan.keyframe_count(np) == 0) {  // nothing to play (the loader refuses such files)
        end_phase();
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
    move.duration_s = detail::fit_move(move, asked, plan.limit_deg_s()).duration_s;
    move_stretched = false;
    u = 0.0;
    backing = false;
    stale = false;
    stage = Stage::GaitMove;
  }

  void apply_params() {
    values = targets;
    pending = false;
    plan.plan(values);
    if (time == 0.0 && passes == 0) {
      start();  // not started yet: it starts at the new first keyframe
    } else {
      stale = true;
    }
  }

  void next_phase() {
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

  void end_phase() {
    if (phase(p).wait) {
      stage = Stage::Wait;
      at_start = false;
    } else {
      next_phase();
    }
  }

  void leave_keyframe() {
    if (k + 1 < plan.keyframe_count(p)) {
      load_move(p, k + 1, true, -1.0, false);
      stage = Stage::Travel;
    } else {
      end_phase();
    }
  }

  void arrive() {
    std::copy(move.to.begin(), move.to.end(), out.begin());  // exactly the keyframe
    const double hold = non_negative(phase(p).keyframes[k].hold_s);
    if (hold > 0.0) {
      stage = Stage::Hold;
      hold_left = hold;
    } else {
      leave_keyframe();
    }
  }

  /// Runs the stages for `dt` seconds; returns the seconds used (waits do not count).
  double advance(double dt) {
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

  void output(std::span<double> out_deg) {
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

  void step(double dt) {
    if (!std::isfinite(dt) || dt < 0.0) dt = 0.0;
    if (paused) dt = 0.0;
    if (stage == Stage::Travel && !backing && stale) reload_forward();
    time += advance(dt);
  }

  /// After a re-plan mid-move: on from the present pose to the new keyframe, in the time left.
  void reload_forward() {
    const double left_s = move.duration_s - u;
    load_move(p, k, true, std::max(left_s, 0.0), true);
  }

  /// Where the sequence is for the operator: (phase, keyframe) reached or travelled to.
  std::pair<std::size_t, std::size_t> location() const {
    const bool behind = (stage == Stage::Travel && backing) || (stage == Stage::Wait && at_start);
    if (!behind) return {p, plan.is_gait(p) ? 0 : k};
    if (k > 0) return {p, k - 1};
    return {p - 1, last_keyframe(p - 1)};
  }

  /// Whether the sequence stands at the start of the loaded move: where a step back arrived,
  /// or just leaving a keyframe (nothing of the move travelled yet).
  bool at_move_start() const {
    return (stage == Stage::Wait && at_start) || (stage == Stage::Travel && !backing && u <= 0.0);
  }

  /// The keyframe a step back from the start of the loaded move travels to (its move
  /// retraced), or why there is none.
  const char* keyframe_behind(std::size_t& lp, std::size_t& lk) const {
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

  /// Why sequence.back is refused now, nullptr when it is not.
  const char* back_refusal() const {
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

  GateOutcome back() {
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

  GateOutcome next() {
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

  GateOutcome pause() {
    if (stage == Stage::Done) return {false, kDone};
    paused = !paused;
    return {true, ""};
  }

  /// Planned seconds left in the phase of location().
  double phase_left() const {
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

  SequenceStatus status() const {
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

  /// A looping sequence has played once round and is back where it started.
  bool pass_complete() const {
    if (passes == 0) return false;
    if (passes > 1) return true;
    if (plan.is_gait(0)) return p != 0 || stage != Stage::GaitMove;
    return p != 0 || k != 0 || stage != Stage::Travel;
  }
};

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
  // Bounded, whatever the file: at most ten thousand seconds' worth of samples or a million.
  const double horizon_s =
      m.plan.total_s() + operator_phase_s * static_cast<double>(spec.phases.size()) + 1.0;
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
