#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// The operator's gates on a running sequence.
enum class SequenceGate : std::uint8_t {
  Next,   ///< at a gate: go on; in an operator-ended gait phase: end it
  Back,   ///< return to the previous keyframe, driven backwards along the same path, and wait there
  Pause,  ///< freeze where it is; again to resume
};

/// What a sequence is doing.
enum class SequenceMode : std::uint8_t {
  Moving,   ///< travelling toward a keyframe, or a gait phase running
  Holding,  ///< at a keyframe, its hold time running
  Waiting,  ///< at a gate: waiting for the operator (next / back)
  Paused,
  Backing,  ///< driven backwards toward the previous keyframe
  Done,     ///< a one-shot sequence past its last phase: holds its last pose
};
const char* sequence_mode_name(SequenceMode mode);  ///< "moving", "waiting for you", ...

/// A sequence's progress, fixed-size for the loop's snapshot (the console shows it).
struct SequenceStatus {
  bool active = false;  ///< false: the selected source is not a sequence (nothing else is set)
  SequenceMode mode = SequenceMode::Moving;
  std::uint16_t phase = 0;  ///< 0-based
  std::uint16_t phase_count = 0;
  std::uint16_t keyframe = 0;        ///< the keyframe reached or travelled to, 0-based in its phase
  std::uint16_t keyframe_count = 0;  ///< of the phase (0 for a gait phase)
  std::array<char, 32> phase_name{};  ///< NUL-terminated, truncated
  bool gait_phase = false;
  /// Seconds left in this phase at clock speed 1; negative when the operator ends it.
  double phase_left_s = 0.0;
  double progress = 0.0;   ///< 0..1 over the whole sequence (by planned time)
  bool can_back = false;   ///< sequence.back has a keyframe to go back to
  bool stretched = false;  ///< a move of this phase was slowed to the robot's joint speed
};

/// A gate's outcome: `why` says why it was refused ("" when done), static text.
struct GateOutcome {
  bool done = false;
  const char* why = "";
};

/// Plays a SequenceSpec on one robot: interpolates its keyframes (never faster than the robot's
/// joint speed: a move that would be is stretched), runs its gait phases, waits at its gates.
/// Pure: time is what step() is given; no clock, no I/O.
///
/// The constructor and set_param() plan (allocate); step(), gate() and the accessors are
/// allocation-free, for the control tick. A parameter change is applied (re-planned) at the next
/// phase boundary, or at once while the sequence waits, is paused, is done or has not moved yet
/// (time 0); the re-plan then runs in the tick, so plan storage is sized at construction for
/// every phase. Applied at once, it never moves the robot by itself: the next move starts from
/// the pose it holds. Keyframe moves use at most 95 % of the robot's joint speed, so the loop's
/// limiter never has to cut them.
class SequencePlayer {
 public:
  SequencePlayer(const RobotModel& robot, SequenceSpec spec);
  ~SequencePlayer();
  SequencePlayer(SequencePlayer&&) noexcept;
  SequencePlayer& operator=(SequencePlayer&&) noexcept;

  const SequenceSpec& spec() const;

  /// Back to the first keyframe (time 0, first phase), not paused; parameters as they are now
  /// (a change that waited for a phase boundary applies). step(0) then outputs that keyframe.
  void restart();
  /// Advances by `dt_s` of sequence time (>= 0: sequences are driven forward; a negative or
  /// non-finite step counts as 0) and writes one angle per module into `out_deg`, every one
  /// finite. `amplitude_factor` derates the waves of gait phases (keyframes are poses: not
  /// scaled).
  void step(double dt_s, Orientation orientation, double amplitude_factor,
            std::span<double> out_deg);
  /// The operator's gates. Next: at a gate goes on (after a step back: forward again); in an
  /// operator-ended gait phase ends it; refused otherwise, and while paused. Back: from a keyframe
  /// or mid-move, back along the same path to the keyframe before (across into the phase before
  /// when that is a keyframe phase), then waits there; refused in or into a gait phase, at the
  /// first keyframe, while stepping back; allowed while paused (it un-pauses). Pause toggles;
  /// refused once done. Allocation-free; `why` is static text.
  GateOutcome gate(SequenceGate gate);
  SequenceStatus status() const;
  /// True once a one-shot sequence has finished its last phase (mode Done).
  bool finished() const;

  /// Seconds of sequence time since restart (pauses and waits do not count).
  double time_s() const;
  /// The planned length at clock speed 1, gait phases ended by the operator not counted.
  double planned_s() const;
  /// The fastest joint speed the plan asks for (deg/s at clock speed 1): at most the robot's
  /// limit for keyframe moves, the gait phases' own peak otherwise.
  double peak_joint_speed_deg_s() const;

  /// The file's parameters: value in effect, and the target a change waits to apply.
  std::size_t param_count() const;
  double param_value(std::size_t index) const;
  double param_target(std::size_t index) const;
  /// Sets parameter `index`'s target (within range: the caller checked). Applied as described
  /// above. False, and the old target kept, when `value` is not finite, `index` is out of range,
  /// or some keyframe angle would not be finite at that value (asin of 2...).
  bool set_param(std::size_t index, double value);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  // Samples with the real player and gates it the way an operator would.
  friend std::vector<std::vector<double>> sample_sequence(const SequenceSpec&, const RobotModel&,
                                                          double, double);
};

/// One move the plan had to slow down: the file asked for `asked_s`, the joints need `needed_s`.
struct StretchedMove {
  std::size_t phase = 0;
  std::size_t keyframe = 0;
  double asked_s = 0.0;
  double needed_s = 0.0;
  std::size_t module = 0;  ///< the joint that needed the most time
};

/// A keyframe angle outside its joint's limits (the loop would clamp it).
struct KeyframeLimit {
  std::size_t phase = 0;
  std::size_t keyframe = 0;
  std::size_t module = 0;
  double angle_deg = 0.0;
  double limit_deg = 0.0;
};

/// A keyframe angle that is not finite for the parameter values checked (asin of 2...).
struct KeyframeNaN {
  std::size_t phase = 0;
  std::size_t keyframe = 0;
  std::size_t module = 0;
};

/// What a sequence asks of a robot at the given parameter values, found before it runs.
struct SequencePreflight {
  std::vector<StretchedMove> stretched;
  std::vector<KeyframeLimit> limits;
  std::vector<KeyframeNaN> not_finite;
  /// Gait phases whose gait fails its own pre-flight (gait/preflight.hpp), by phase index.
  std::vector<std::size_t> gait_phases_failing;
  double planned_s = 0.0;
  double peak_joint_speed_deg_s = 0.0;

  /// Stretching is reported, not an error: the sequence runs, slower than written.
  bool ok() const { return limits.empty() && not_finite.empty() && gait_phases_failing.empty(); }
};

/// Plans `spec` on `robot` at parameter values `params` (one per spec.params; empty: the file's
/// values) and reports what the plan found.
SequencePreflight preflight_sequence(const SequenceSpec& spec, const RobotModel& robot,
                                     std::span<const double> params = {});

/// The joint angles of each keyframe of `spec` at `params` (empty: the file's), in order over all
/// keyframe phases: what the statics check and the sinusoid fit read. NaN where not finite.
struct KeyframePose {
  std::size_t phase = 0;
  std::size_t keyframe = 0;
  std::vector<double> angles_deg;
};
std::vector<KeyframePose> keyframe_poses(const SequenceSpec& spec,
                                         std::span<const double> params = {});

/// The whole sequence sampled every `dt_s` (its planned path, gait phases included; an
/// operator-ended gait phase runs for `operator_phase_s`), one row of module angles per sample:
/// the trajectories `--fit` fits sines to.
std::vector<std::vector<double>> sample_sequence(const SequenceSpec& spec, const RobotModel& robot,
                                                 double dt_s, double operator_phase_s = 5.0);

}  // namespace snake
