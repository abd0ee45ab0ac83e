// A recorded run's goals as a motion source: repeating a good run, or a teach-in, on the robot.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "snake/control/motion_source.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/replay/recording.hpp"

namespace snake {

/// The part of a recording that moved (from its first Running or Stopping row to its last one
/// before the run was interrupted: a fault, a stop, a disarm), its goals played back as desired
/// angles on the robot. The loop blends into it, limits and supervises it like any gait; it
/// holds its first pose while the loop blends in (the blend brings the body there), then plays
/// the rows with linear interpolation between them, at most as fast as they were recorded
/// (gait.slower slows it, gait.reverse plays it backwards down to its start), and reports
/// finished() at its last row: the loop ramps to rest and holds. The goals are played as
/// recorded, whatever the robot's orientation; derating does not scale them (they are poses,
/// as a sequence's keyframes are). No parameters.
///
/// Built only by make_recording_motion(), which checks the recording against the robot.
/// Copyable (the app keeps one checked copy and hands the loop another).
class RecordingMotion final : public MotionSource {
 public:
  /// The shortest blend into the first pose, seconds.
  static constexpr double kMinTransitionS = 3.0;

  std::string_view name() const override { return name_; }
  std::string_view kind() const override { return "replay"; }
  void restart() override;
  void step(const MotionStep& step, std::span<double> out_deg) override;
  std::size_t param_count() const override { return 0; }
  MotionParam param(std::size_t) const override { return {}; }
  void param_values(std::span<double>, std::span<double>) const override {}
  std::size_t find_param(std::string_view) const override { return 0; }
  void set_param_target(std::size_t, double) override {}
  double file_value(std::size_t) const override { return 0.0; }
  /// The fraction of the run played, times 360 (below 360 at its end).
  double phase_deg() const override;
  double time_s() const override { return time_s_; }
  double transition_s() const override { return transition_s_; }
  /// The fastest any joint moved between two of the rows played (deg/s).
  double peak_joint_speed_deg_s() const override { return peak_deg_s_; }
  bool finished() const override { return time_s_ >= duration_s(); }

  std::size_t modules() const { return modules_; }
  std::size_t rows() const { return times_s_.size(); }
  /// Seconds from the first row played to the last.
  double duration_s() const { return times_s_.empty() ? 0.0 : times_s_.back(); }
  /// The recording's time of the first row played, and that row's index in Recording::rows.
  double first_row_t_s() const { return first_t_s_; }
  std::size_t first_row() const { return first_row_; }
  /// The goals played at source time `t_s` (clamped to the run): one per module.
  void sample(double t_s, std::span<double> out_deg) const;
  /// One line for the log and the picker: the file, the rows and times played, what was left.
  const std::string& description() const { return description_; }

 private:
  friend std::unique_ptr<RecordingMotion> make_recording_motion(const Recording&, const RobotModel&,
                                                                std::string&);
  RecordingMotion() = default;
  /// The goals between row `r` and the next at source time `t_s` (row r's alone at the last).
  void write(std::size_t r, double t_s, std::span<double> out_deg) const;

  std::string name_;
  std::string description_;
  std::size_t modules_ = 0;
  std::size_t first_row_ = 0;
  double first_t_s_ = 0.0;
  std::vector<double> times_s_;  ///< per row played, from 0, strictly increasing
  std::vector<double> goals_;    ///< row-major: rows() x modules_, every value finite
  double peak_deg_s_ = 0.0;
  double transition_s_ = kMinTransitionS;
  double time_s_ = 0.0;
  std::size_t cursor_ = 0;  ///< the row at or before time_s_: the search starts there
};

/// The recording `recording` as a motion source for `robot`, or null with `error` set to why
/// not: another number of modules (both named), a recording that never ran (no Running or
/// Stopping row) or moved for one row only, a module with no finite goal among the rows played, a
/// goal outside the module's joint limits (its time, row, module and servo id: refused, never
/// clamped), a time that does not increase. NaN goals hold the module's previous finite goal (its
/// first finite one before it). Named "replay:" and the file's name. Its blend takes at least
/// RecordingMotion::kMinTransitionS, longer when the first pose is far from straight (at half
/// the joint speed limit).
std::unique_ptr<RecordingMotion> make_recording_motion(const Recording& recording,
                                                       const RobotModel& robot, std::string& error);

}  // namespace snake
