#pragma once
// Private to the gait module: the state of a playing sequence, shared by the player's state
// machine (sequence_player.cpp) and its operator gates and status (sequence_gates.cpp).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "sequence_plan.hpp"
#include "snake/gait/gait_sampler.hpp"
#include "snake/gait/sequence_player.hpp"
#include "snake/gait/wave_phase.hpp"

namespace snake {
namespace detail {

enum class Stage : std::uint8_t {
  Travel,    ///< along `move` toward keyframe (p, k), forward or backing
  Hold,      ///< at keyframe (p, k), its hold time running
  Wait,      ///< at a gate (or where a step back arrived)
  GaitMove,  ///< the move into gait phase p
  GaitRun,   ///< gait phase p running
  Done,
};

/// Durations of the file: a negative or non-finite one counts as 0.
inline double non_negative(double x) {
  return std::isfinite(x) && x > 0.0 ? x : 0.0;
}

}  // namespace detail

struct SequencePlayer::Impl {
  using Stage = detail::Stage;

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

  Impl(const RobotModel& r, SequenceSpec s);

  const SequencePhase& phase(std::size_t i) const { return spec.phases[i]; }
  std::size_t last_keyframe(std::size_t i) const { return plan.keyframe_count(i) - 1; }
  void start();
  /// Loads the move into keyframe (pp, kk): forward from the present pose, or backward (from
  /// its planned start to the present pose, entered at its end). `asked` < 0: the plan's time.
  void load_move(std::size_t pp, std::size_t kk, bool forward, double asked, bool from_rest);
  const GaitSpec* gait_of(std::size_t i) const { return phase(i).gait ? &*phase(i).gait : nullptr; }
  /// The gait of phase p at its present wave phase into `frame`.
  void sample_gait();
  void enter_gait_run();
  void enter_phase(std::size_t np);
  void apply_params();
  void next_phase();
  void end_phase();
  void leave_keyframe();
  void arrive();
  /// Runs the stages for `dt` seconds; returns the seconds used (waits do not count).
  double advance(double dt);
  void output(std::span<double> out_deg);
  void step(double dt);
  /// After a re-plan mid-move: on from the present pose to the new keyframe, in the time left.
  void reload_forward();
  /// Where the sequence is for the operator: (phase, keyframe) reached or travelled to.
  std::pair<std::size_t, std::size_t> location() const;
  /// Whether the sequence stands at the start of the loaded move: where a step back arrived,
  /// or just leaving a keyframe (nothing of the move travelled yet).
  bool at_move_start() const;
  /// The keyframe a step back from the start of the loaded move travels to (its move
  /// retraced), or why there is none.
  const char* keyframe_behind(std::size_t& lp, std::size_t& lk) const;
  /// Why sequence.back is refused now, nullptr when it is not.
  const char* back_refusal() const;
  GateOutcome back();
  GateOutcome next();
  GateOutcome pause();
  /// Planned seconds left in the phase of location().
  double phase_left() const;
  SequenceStatus status() const;
  /// A looping sequence has played once round and is back where it started.
  bool pass_complete() const;
};

}  // namespace snake
