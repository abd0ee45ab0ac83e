#pragma once
// Private to the gait module: a sequence's plan (concrete keyframe poses, their tangents and the
// durations of the moves between them, stretched to the robot's joint speed) and the moves the
// player travels.

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

#include "snake/gait/sequence_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake::detail {

/// Share of the robot's joint speed a planned move may use: the loop's limiter never has to cut.
constexpr double kSpeedMargin = 0.95;

/// The speed a plan may use on `robot` (deg/s): its joint speed with the margin, never 0.
double move_speed_limit(const RobotModel& robot);
/// The acceleration a smooth move may use (deg/s^2): the robot's with the margin, so the loop's
/// limiter does not have to cut a smooth move either.
double move_accel_limit(const RobotModel& robot);

/// One move of every joint from one pose to another: linear (constant speed) or a cubic Hermite
/// with the given end velocities (deg/s). Storage sized once; set up allocation-free.
struct Move {
  std::vector<double> from, to, v_from, v_to;
  double duration_s = 0.0;
  bool linear = false;

  explicit Move(std::size_t modules = 0)
      : from(modules), to(modules), v_from(modules), v_to(modules) {}
};

/// The pose of `move` at `t_s` (clamped to 0..duration) into `out`.
void move_pose(const Move& move, double t_s, std::span<double> out);
/// The joint velocity (deg/s) of `move`'s joint `j` at `t_s`, for the tests of continuity.
double move_velocity(const Move& move, std::size_t j, double t_s);
/// The fastest joint speed of `move` (deg/s), exactly (the Hermite's speed is a quadratic).
double move_peak_speed(const Move& move);

struct MoveFit {
  double duration_s = 0.0;
  std::size_t module = 0;  ///< the joint that needs the most time
};
/// The shortest duration >= `asked_s` at which `move` (its duration ignored) stays within
/// `limit_deg_s` on every joint, and a smooth one within `accel_limit_deg_s2` too. End velocities
/// must be within the limit. Allocation-free.
MoveFit fit_move(const Move& move, double asked_s, double limit_deg_s,
                 double accel_limit_deg_s2 = std::numeric_limits<double>::infinity());

/// The plan of a sequence on a robot for some parameter values. Constructed (allocating) once per
/// sequence; plan() then runs allocation-free, so a re-plan may run in the control tick.
class SequencePlan {
 public:
  SequencePlan(const RobotModel& robot, const SequenceSpec& spec);

  /// Plans at `params` (one per spec param). Angles that are not finite fall back to the previous
  /// keyframe's (0 for the first); angles beyond a joint's limits are clamped.
  void plan(std::span<const double> params);
  /// Whether every keyframe angle is finite at `params`.
  bool all_finite(std::span<const double> params) const;

  std::size_t modules() const { return modules_; }
  std::size_t phase_count() const { return spec_.phases.size(); }
  std::size_t keyframe_count(std::size_t p) const { return spec_.phases[p].keyframes.size(); }
  bool is_gait(std::size_t p) const { return spec_.phases[p].is_gait(); }

  /// Keyframe k of phase p: its planned (clamped) pose, its tangent (deg/s), the evaluated angles
  /// before clamping (NaN where not finite), the planned move into it (0 for the very first
  /// keyframe) and the joint that set a stretched move's time.
  std::span<const double> pose(std::size_t p, std::size_t k) const;
  std::span<const double> tangent(std::size_t p, std::size_t k) const;
  std::span<const double> raw(std::size_t p, std::size_t k) const;
  double move_s(std::size_t p, std::size_t k) const { return move_s_[index(p, k)]; }
  double peak_s(std::size_t p, std::size_t k) const { return peak_[index(p, k)]; }
  std::size_t stretch_module(std::size_t p, std::size_t k) const {
    return stretch_module_[index(p, k)];
  }
  /// Whether the move into keyframe k was slowed to the joints' speed.
  bool stretched(std::size_t p, std::size_t k) const;
  bool phase_stretched(std::size_t p) const { return phase_stretched_[p] != 0; }

  /// The looping move from the last phase's end into the first keyframe (loop files only).
  double loop_move_s() const { return loop_move_s_; }
  std::size_t loop_stretch_module() const { return loop_stretch_module_; }
  bool loop_stretched() const;

  /// Where phase p ends as planned (a keyframe phase's last pose; a gait phase's pose at its
  /// planned end, or at its start when the operator ends it) and the pose a gait phase starts
  /// from (upright, undarated).
  std::span<const double> end_pose(std::size_t p) const;
  std::span<const double> gait_start_pose(std::size_t p) const;
  /// A gait phase's own running time (0 when the operator ends it), its planned entry move and
  /// its peak joint speed.
  double gait_run_s(std::size_t p) const { return gait_run_s_[p]; }
  double gait_move_s(std::size_t p) const { return gait_move_s_[p]; }

  /// Planned seconds of phase p (entry move, moves and holds, or gait run) and where it starts.
  double phase_s(std::size_t p) const { return phase_s_[p]; }
  double phase_start_s(std::size_t p) const { return phase_start_s_[p]; }
  double total_s() const { return total_s_; }
  double peak_speed_deg_s() const { return peak_speed_; }
  double limit_deg_s() const { return limit_; }
  double accel_limit_deg_s2() const { return accel_limit_; }

 private:
  std::size_t index(std::size_t p, std::size_t k) const { return first_[p] + k; }
  void plan_phase_moves(std::size_t p);

  const RobotModel& robot_;
  const SequenceSpec& spec_;
  std::size_t modules_ = 0;
  double limit_ = 0.0;
  double accel_limit_ = 0.0;
  std::vector<std::size_t> first_;            ///< per phase: index of its first keyframe
  std::vector<double> raw_, pose_, tangent_;  ///< [keyframe][module]
  std::vector<double> move_s_, base_s_, peak_;
  std::vector<std::size_t> stretch_module_;
  std::vector<unsigned char> phase_stretched_;
  std::vector<double> gait_start_, gait_end_;  ///< [phase][module], gait phases only
  std::vector<double> gait_run_s_, gait_move_s_, gait_peak_, gait_own_peak_;
  std::vector<double> phase_s_, phase_start_s_;
  double total_s_ = 0.0;
  double peak_speed_ = 0.0;
  double loop_move_s_ = 0.0;
  std::size_t loop_stretch_module_ = 0;
  Move scratch_;  ///< one move, for fitting
};

}  // namespace snake::detail
