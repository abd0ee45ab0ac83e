// The dry run's body on the ground: steps the locomotion model on the simulated servos' measured
// angles and feeds each joint's load torque back to its servo as a load current.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sim_world.hpp"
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

}  // namespace

void SimBus::start_world(const SimBusOptions& options) {
  if (!options.locomotion) return;
  LocomotionOptions lo = locomotion_options(robot_);
  if (options.friction_along) lo.friction_along = *options.friction_along;
  if (options.friction_across) lo.friction_across = *options.friction_across;
  std::vector<double> angles(robot_.module_count(), 0.0);
  const std::span<const sim::SimulatedServo> servos = chain_->servos();
  for (std::size_t n = 0; n < angles.size() && n < servos.size(); ++n) {
    angles[n] = robot_.servo_to_joint_deg(n, measured_servo_deg(servos[n]));
  }
  world_ = std::make_unique<World>(robot_, lo, std::move(angles));
  const ServoModelInfo* model = servo_model_named(robot_.servo_model);
  if (model != nullptr && model->motor.stall_current_ma > 0.0) {
    world_->nm_per_ma = model->motor.stall_torque_nm / model->motor.stall_current_ma;
  }
}

void SimBus::step_world() {
  World& w = *world_;
  const double now = clock_->now_s;
  if (std::isnan(w.last_s)) {
    w.last_s = now;  // the first tick: the body starts here, whatever the clock's origin
    return;
  }
  if (now - w.last_s < kWorldStepS) return;
  const std::span<sim::SimulatedServo> servos = chain_->servos();
  for (std::size_t n = 0; n < w.joint_deg.size() && n < servos.size(); ++n) {
    w.joint_deg[n] = robot_.servo_to_joint_deg(n, measured_servo_deg(servos[n]));
  }
  w.model.step(w.joint_deg, now - w.last_s);
  w.last_s = now;
  if (w.nm_per_ma <= 0.0) return;
  const WorldSample& sample = w.model.sample();
  for (std::size_t n = 0; n < sample.joint_torque_nm.size() && n < servos.size(); ++n) {
    const double servo_nm = robot_.modules[n].direction * sample.joint_torque_nm[n];
    const double load_ma = servo_nm / w.nm_per_ma;
    servos[n].set_body_load_ma(load_ma);
  }
}

const WorldSample* SimBus::world() const {
  return world_ ? &world_->model.sample() : nullptr;
}

}  // namespace snake
