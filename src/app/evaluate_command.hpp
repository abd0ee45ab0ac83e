// --evaluate: each gait run headless on the dry run's locomotion model, a table of the results.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "options.hpp"
#include "snake/control/loop_config.hpp"
#include "snake/gait/gait_spec.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake::app {

/// What one gait did in its run: measured from the moment it was started (after arming), in the
/// frame of the body's axis at that moment (along: toward the head; across: to the robot's left).
struct GaitEvaluation {
  std::string gait;
  double duration_s = 0.0;  ///< run time from the start command
  double along_m = 0.0;     ///< displacement of the centre of mass along the initial axis
  double across_m = 0.0;    ///< ... across it, + to the robot's left
  double heading_change_deg = 0.0;
  double mean_speed_m_s = 0.0;  ///< net displacement / duration
  double path_m = 0.0;          ///< path length of the centre of mass
  /// Mechanical energy per kg and metre of net displacement (J/(kg m)); NaN when the body
  /// barely moved (under 1 cm): no meaningful cost.
  double cost_of_transport = 0.0;
  double peak_torque_nm = 0.0;  ///< the largest |joint torque| of any module at any step
  std::size_t peak_torque_module = 0;
  double rms_torque_nm = 0.0;  ///< the largest RMS joint torque of a module over the run
  std::size_t rms_torque_module = 0;
  double hottest_c = 0.0;  ///< the hottest servo's temperature at the end
  std::size_t hottest_module = 0;
  std::string ended;  ///< "running" when all went well, else the state and why
};

/// Runs `gait` on a fresh dry run (SimBus with `sim`, the locomotion model on) for `duration_s`
/// of virtual time after arming and starting it, ticking at `loop.rate_hz` without real-time
/// pacing. Deterministic for a given seed.
GaitEvaluation evaluate_gait(const RobotModel& robot, const GaitSpec& gait,
                             const SimBusOptions& sim, const LoopConfig& loop, double duration_s);

/// The table (or CSV) of `results`, a header line first; every line ends with '\n'.
std::string evaluation_table(const std::vector<GaitEvaluation>& results, bool csv);

/// --evaluate: every gait named (none: the library's gaits) with `gaits` as --set made them.
/// Prints the table to stdout; returns 0, or 3 when a gait ended in a fault or a stop.
int run_evaluate(const Options& options, const RobotModel& robot,
                 const std::vector<GaitSpec>& gaits, const SimBusOptions& sim);

}  // namespace snake::app
