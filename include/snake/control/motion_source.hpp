#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "snake/gait/gait_spec.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// What the loop tells a motion source each tick.
struct MotionStep {
  double wall_dt_s = 0.0;  ///< measured period of this tick (parameter ramps use it)
  /// How far the source's own time moves this tick: wall time times speed, direction and the
  /// stop ramp's scale (0 while holding, so a held source does not move).
  double source_dt_s = 0.0;
  Orientation orientation = Orientation::Upright;
  double amplitude_factor = 1.0;  ///< thermal / current derating of the waves
  /// What a parameter ramp may add to the joints' speed: what the source's own motion (at
  /// `clock_speed`) leaves of `joint_speed_limit_deg_s`, and never less than `min_edit_share` of
  /// it, so an edit still progresses on a source that already runs at the limit. The source works
  /// it out only while an edit is under way (edit_budget_deg_s()).
  double joint_speed_limit_deg_s = 0.0;
  double clock_speed = 1.0;
  double min_edit_share = 0.1;
  /// The loop is blending into the source this tick (starting, resuming, switching). A sequence
  /// holds still meanwhile: the blend takes the body to its pose, then it plays, so the two
  /// motions never add up beyond what the joints can.
  bool blending_in = false;
};

/// The edit budget of `step` for a source whose own peak joint speed is `own_peak_deg_s` at clock
/// speed 1 (see MotionStep).
inline double edit_budget_deg_s(const MotionStep& step, double own_peak_deg_s) {
  const double limit = step.joint_speed_limit_deg_s;
  const double left =
      limit - own_peak_deg_s * (step.clock_speed < 0 ? -step.clock_speed : step.clock_speed);
  return left > step.min_edit_share * limit ? left : step.min_edit_share * limit;
}

/// One tunable number of a source, as the views and the recording see it.
struct MotionParam {
  std::string_view path;
  double value = 0.0;   ///< in effect now
  double target = 0.0;  ///< where a live edit is ramping it
  ParamRange range;
};

/// What produces the desired joint angles each tick: a differentiable gait, a keyframe sequence;
/// replayed recordings and teach-in next. The loop blends between sources, derates,
/// limits and supervises whatever this returns, and knows nothing else of its kind.
///
/// Control thread only. step() and sample() run in the tick: allocation-free, no I/O.
class MotionSource {
 public:
  virtual ~MotionSource() = default;

  virtual std::string_view name() const = 0;
  /// "gait", "sequence", "replay": for the status bar and the recording.
  virtual std::string_view kind() const = 0;

  /// Back to its beginning (time and phase 0), ramps finished. Outside the tick is best: it may
  /// allocate the first time.
  virtual void restart() = 0;

  /// Advances the source by one tick and writes one desired angle per module into `out_deg`
  /// (joint limits are the loop's business, not the source's). Every value written is finite.
  virtual void step(const MotionStep& step, std::span<double> out_deg) = 0;

  /// Its live-tunable parameters, in a stable order.
  virtual std::size_t param_count() const = 0;
  virtual MotionParam param(std::size_t index) const = 0;
  /// Every parameter's value and target at once (as many as fit), for the snapshot each tick.
  virtual void param_values(std::span<double> values, std::span<double> targets) const = 0;
  /// param_count() when there is no such parameter.
  virtual std::size_t find_param(std::string_view path) const = 0;
  /// Sets where parameter `index` ramps to; the caller has checked it is finite and clamped it to
  /// the parameter's range. The source ramps it no faster than the edit budget allows.
  virtual void set_param_target(std::size_t index, double value) = 0;
  /// The value parameter `index` has in the source's file (where steering centres).
  virtual double file_value(std::size_t index) const = 0;

  /// Where the source is in its own cycle, degrees in [0, 360), and its own time, seconds.
  virtual double phase_deg() const = 0;
  virtual double time_s() const = 0;
  /// Seconds a blend into this source takes when it starts or is switched to.
  virtual double transition_s() const = 0;
  /// Upper bound of the joint speed its own motion asks for at clock speed 1 (deg/s).
  virtual double peak_joint_speed_deg_s() const = 0;

  // Sequences (keyframes and phases, operator gates). A source without gates refuses them.
  /// sequence.next / .back / .pause. In the tick: allocation-free.
  virtual GateOutcome sequence_gate(SequenceGate) {
    return {false, "the selected motion is not a sequence"};
  }
  /// Where a sequence is; inactive for other sources.
  virtual SequenceStatus sequence_status() const { return {}; }
  /// A one-shot sequence past its last phase: the loop ramps to rest and holds.
  virtual bool finished() const { return false; }
};

}  // namespace snake
