// The dry run's body on the ground: steps the locomotion model on the simulated servos' measured
// angles and feeds each joint's load torque back to its servo as a load current.
#include "sim_world.hpp"

#include <cmath>
#include <vector>

#include "snake/model/servo_model.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake {

namespace {

/// The model steps at most this often: 50 steps per gait cycle are enough (locomotion.md), a
/// 0.5 Hz gait gets 200 and a 2 Hz one 50, and a 1 kHz loop does not pay for it every tick.
constexpr double kWorldStepS = 0.01;

/// The servo's measured shaft angle, unrounded: the body moves as the servos really do, lag and
/// faults included.
double measured_servo_deg(const sim::SimulatedServo& servo) {
  const ServoUnits& units = servo.model().units;
  return (servo.position_ticks() - units.centre_tick) * units.deg_per_tick();
}

LocomotionOptions ground_options(const RobotModel& robot, const SimBusOptions& options) {
  LocomotionOptions lo = locomotion_options(robot);
  if (options.friction_along) lo.friction_along = *options.friction_along;
  if (options.friction_across) lo.friction_across = *options.friction_across;
  return lo;
}

std::vector<double> joint_angles(const RobotModel& robot,
                                 const std::vector<sim::SimulatedServo*>& servos) {
  std::vector<double> angles(robot.module_count(), 0.0);
  for (std::size_t n = 0; n < angles.size() && n < servos.size(); ++n) {
    angles[n] = robot.servo_to_joint_deg(n, measured_servo_deg(*servos[n]));
  }
  return angles;
}

}  // namespace

GroundBody::GroundBody(const RobotModel& robot, const SimBusOptions& options,
                       std::vector<sim::SimulatedServo*> servos)
    : robot_(robot),
      servos_(std::move(servos)),
      model_(robot, ground_options(robot, options), joint_angles(robot, servos_)),
      joint_deg_(robot.module_count(), 0.0) {
  const ServoModelInfo* model = servo_model_named(robot.servo_model);
  if (model != nullptr && model->motor.stall_current_ma > 0.0) {
    nm_per_ma_ = model->motor.stall_torque_nm / model->motor.stall_current_ma;
  }
}

void GroundBody::step(double now_s) {
  if (std::isnan(last_s_)) {
    last_s_ = now_s;  // the first tick: the body starts here, whatever the clock's origin
    return;
  }
  if (now_s - last_s_ < kWorldStepS) return;
  for (std::size_t n = 0; n < joint_deg_.size() && n < servos_.size(); ++n) {
    joint_deg_[n] = robot_.servo_to_joint_deg(n, measured_servo_deg(*servos_[n]));
  }
  model_.step(joint_deg_, now_s - last_s_);
  last_s_ = now_s;
  if (nm_per_ma_ <= 0.0) return;
  const WorldSample& sample = model_.sample();
  for (std::size_t n = 0; n < sample.joint_torque_nm.size() && n < servos_.size(); ++n) {
    const double servo_nm = robot_.modules[n].direction * sample.joint_torque_nm[n];
    servos_[n]->set_body_load_ma(servo_nm / nm_per_ma_);
  }
}

void SimBus::start_world(const SimBusOptions& options) {
  if (!options.locomotion) return;
  std::vector<sim::SimulatedServo*> servos;
  for (sim::SimulatedServo& s : chain_->servos()) servos.push_back(&s);
  world_ = std::make_unique<World>(World{GroundBody(robot_, options, std::move(servos))});
}

void SimBus::step_world() {
  world_->body.step(clock_->now_s);
}

const WorldSample* SimBus::world() const {
  return world_ ? &world_->body.sample() : nullptr;
}

}  // namespace snake
