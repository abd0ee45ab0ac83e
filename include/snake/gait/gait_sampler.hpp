#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "snake/gait/gait_spec.hpp"
#include "snake/gait/wave_phase.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// The joint angles a gait asks for at one instant, one entry per module (0 = head).
struct GaitFrame {
  std::vector<double> raw_deg;        ///< the equation's value, before the joint limits
  std::vector<double> desired_deg;    ///< raw_deg clamped to each joint's limits
  std::vector<std::uint8_t> clamped;  ///< 1 where the limit changed the value
  std::size_t clamp_count = 0;

  explicit GaitFrame(std::size_t modules = 0)
      : raw_deg(modules), desired_deg(modules), clamped(modules) {}
};

/// Evaluates gaits on one robot. Pure and allocation-free once the frame is sized: safe to call
/// from the control tick.
class GaitSampler {
 public:
  explicit GaitSampler(const RobotModel& robot);

  /// Fills `out` (sized to the robot) with the angles of `gait` at the integrated `phase`
  /// (reset for this gait; components it does not hold count as phase 0).
  /// `amplitude_factor` scales the waves (not the offsets): thermal derating.
  void sample(const GaitSpec& gait, const WavePhase& phase, Orientation orientation, GaitFrame& out,
              double amplitude_factor = 1.0) const;

  /// The raw angle of one module (no clamping), for tests and the pre-flight check.
  double raw_angle(const GaitSpec& gait, std::size_t module, const WavePhase& phase,
                   Orientation orientation) const;

 private:
  const RobotModel& robot_;
};

}  // namespace snake
