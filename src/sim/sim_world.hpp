// Private to src/sim: the dry run's body on the ground (sim_world.cpp), fed by simulated servos
// of one bus (SimBus) or of several (SplitSimBus).
#pragma once

#include <limits>
#include <vector>

#include "snake/kinematics/locomotion.hpp"
#include "snake/sim/sim_bus.hpp"
#include "snake/sim/simulated_servo.hpp"

namespace snake {

/// The locomotion model stepped (at most every 10 ms of the caller's clock) on the measured
/// angles of the robot's servos, each joint's load torque fed back to its servo as a load
/// current (the model's torque constant, stall torque over stall current), which heats it.
class GroundBody {
 public:
  /// `servos`: one per module of `robot`, in module order; they must outlive the body.
  GroundBody(const RobotModel& robot, const SimBusOptions& options,
             std::vector<sim::SimulatedServo*> servos);
  /// Steps the model to `now_s` when a step is due (the first call only sets the start).
  void step(double now_s);
  const WorldSample& sample() const { return model_.sample(); }

 private:
  const RobotModel& robot_;
  std::vector<sim::SimulatedServo*> servos_;
  LocomotionModel model_;
  std::vector<double> joint_deg_;  // scratch: the servos' measured joint angles
  double nm_per_ma_ = 0.0;         // the servo's torque constant
  double last_s_ = std::numeric_limits<double>::quiet_NaN();  // NaN: not stepped yet
};

struct SimBus::World {
  GroundBody body;
};

}  // namespace snake
