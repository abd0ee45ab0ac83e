#pragma once

#include <span>
#include <vector>

#include "snake/control/motion_source.hpp"

namespace snake {

/// Turns a motion source into the loop's target angles: blends from a captured pose into the
/// source (starting, switching, swapping axes) or into the straight pose (homing), holds a pose
/// exactly, and ramps a stop down. Pure state: no bus, no clock; allocation-free after
/// construction.
class Setpoints {
 public:
  explicit Setpoints(std::size_t modules);

  /// Holds `pose_deg` exactly: the target stops changing at once; any blend or homing ends.
  void hold(std::span<const double> pose_deg);
  /// Starts a blend from `from_deg` toward the moving source (or, when `home`, the straight
  /// pose) over `duration_s` of blend time.
  void blend_from(std::span<const double> from_deg, double duration_s, bool home = false);

  bool blending() const { return blend_duration_s_ > 0.0; }
  bool homing() const { return homing_; }
  /// Whether the last compute() finished the homing blend (the robot now holds straight).
  bool reached_home() const { return reached_home_; }

  /// The targets of one tick. `moving`: the source plays (running or stopping); `scale` is the
  /// stop ramp's factor, 1 while running, falling to 0 while stopping: both the source's time and
  /// the blend's progress advance by dt * scale, so a stop during a blend freezes the blend too.
  std::span<const double> compute(MotionSource* source, bool moving, double scale,
                                  const MotionStep& step);

  std::span<const double> target() const { return target_; }
  std::span<const double> hold_pose() const { return hold_; }

 private:
  std::vector<double> from_, hold_, target_;
  double blend_elapsed_s_ = 0.0;
  double blend_duration_s_ = 0.0;
  bool homing_ = false;
  bool reached_home_ = false;
};

}  // namespace snake
