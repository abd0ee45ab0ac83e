#pragma once

#include <cstddef>
#include <vector>

#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// What one full cycle of a gait asks of a robot, checked before it is run.
struct PreflightReport {
  struct ClampedJoint {
    std::size_t module = 0;
    double worst_raw_deg = 0.0;     ///< the value furthest beyond the limit
    double limit_deg = 0.0;         ///< the limit it was clamped to
    double fraction_clamped = 0.0;  ///< share of the cycle's samples that were clamped
  };

  double cycle_s = 0.0;  ///< 0 for a gait that does not move with time
  std::size_t samples = 0;
  std::vector<ClampedJoint> clamped;
  double peak_speed_deg_s = 0.0;  ///< fastest commanded joint speed at speed x1
  std::size_t peak_speed_module = 0;
  double max_joint_speed_deg_s = 0.0;  ///< the robot's limit

  bool speed_ok() const { return peak_speed_deg_s <= max_joint_speed_deg_s; }
  bool ok() const { return clamped.empty() && speed_ok(); }
};

/// The length of one full cycle: the longest period of any moving sine component (0 if none).
double gait_cycle_s(const GaitSpec& gait);

/// Samples one full cycle of `gait` on `robot` and reports clamped joints and peak joint speed.
PreflightReport preflight(const GaitSpec& gait, const RobotModel& robot,
                          Orientation orientation = Orientation::Upright);

}  // namespace snake
