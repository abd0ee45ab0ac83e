#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "snake/model/robot_model.hpp"

namespace snake {

/// Why a goal differs from what was asked, per module (bits; 0 = passed through unchanged).
namespace clamp_bits {
inline constexpr std::uint8_t kPosition = 1 << 0;      ///< beyond the joint's limits
inline constexpr std::uint8_t kSpeed = 1 << 1;         ///< would move faster than the servo may
inline constexpr std::uint8_t kAcceleration = 1 << 2;  ///< would change speed too abruptly
}  // namespace clamp_bits

/// The last line before the servos: turns target joint angles into goals that respect each
/// joint's limits, the robot's maximum joint speed and its acceleration bound, so that no tick
/// ever asks for a jump, whatever the gait, a blend or an operator edit did. Speed is reduced
/// ahead of the target so the goal arrives without overshoot. Allocation-free after
/// construction; safe for the control tick.
class Limiter {
 public:
  explicit Limiter(const RobotModel& robot);

  /// Starts from `pose_deg` at rest (arming: goal = present), clamped to the joint limits.
  void reset(std::span<const double> pose_deg);

  /// Moves every goal toward `target_deg` as far as `dt_s` allows.
  void step(std::span<const double> target_deg, double dt_s);

  std::span<const double> goal_deg() const { return goal_; }
  /// Whether every goal has reached `target_deg` (within the tolerances) and stands still.
  bool at_rest(std::span<const double> target_deg, double tolerance_deg = 0.01,
               double tolerance_deg_s = 0.5) const;
  std::span<const double> velocity_deg_s() const { return velocity_; }
  /// clamp_bits per module from the last step.
  std::span<const std::uint8_t> clamps() const { return clamps_; }
  std::size_t clamp_count() const { return clamp_count_; }
  /// Targets of the last step that were not finite numbers (each held its goal instead).
  std::size_t nonfinite_count() const { return nonfinite_count_; }

 private:
  const RobotModel& robot_;
  std::vector<double> goal_;
  std::vector<double> velocity_;
  std::vector<std::uint8_t> clamps_;
  std::vector<double> previous_target_;
  std::size_t clamp_count_ = 0;
  std::size_t nonfinite_count_ = 0;
};

}  // namespace snake
