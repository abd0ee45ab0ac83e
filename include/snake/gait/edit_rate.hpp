#pragma once

#include <string_view>

#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// The fastest a live edit may move the parameter at `param_path` of `gait` (its units per second)
/// so that the edit alone moves no joint of `robot` faster than `joint_budget_deg_s`: derived from
/// the parameter's effect on the joints (d angle / d value, worst module over both orientations,
/// at amplitude factor 1: a spatial frequency moves the tail far more than the head).
///
/// A temporal frequency (and the corner bend's modules_per_cycle) moves no joint by itself, since
/// the phase is integrated: it changes joint speed. Its rate keeps the joint acceleration the edit
/// causes within `joint_budget_deg_s` per second and within the robot's max_joint_accel_deg_s2.
///
/// The bound holds for one parameter moving at a time, at the gait's current values of the others
/// (call it again as they change). A parameter with no effect at the moment still gets a finite
/// rate: a sweep of its whole range takes at least kMinRangeSweepS.
/// Positive and finite for every parameter gait_params() lists when the budget is positive and
/// the gait's values are finite; 0 for an unknown path or a budget that is not positive and
/// finite. Allocation-free: safe to call in the tick.
double max_edit_rate(const GaitSpec& gait, std::string_view param_path, const RobotModel& robot,
                     double joint_budget_deg_s);

/// The shortest time in which a live edit may sweep a parameter's whole range.
constexpr double kMinRangeSweepS = 0.1;

/// An upper bound on the gait's own peak joint speed (deg/s) at clock speed 1: the sum over its
/// sine components of amplitude * scale * |temporal| (in radians) plus the corner bend's travel
/// (angle / 2 per module of travel), worst module over both orientations. Joint limits only make
/// the real speed lower. Allocation-free.
double peak_joint_speed_deg_s(const GaitSpec& gait, const RobotModel& robot);

/// Whether `value` is finite and inside `range` (NaN is never in range).
bool finite_in_range(double value, const ParamRange& range);

}  // namespace snake
