// A control loop on simulated servos driven tick by tick with a virtual clock at 100 Hz: what
// the loop-level control tests share.
#pragma once

#include <catch2/catch.hpp>

#include <cstdint>
#include <utility>
#include <vector>

#include "control_fixtures.hpp"
#include "snake/control/control_loop.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake::test {

struct LoopRig {
  RobotModel model;
  SimBus bus;
  ControlLoop loop;
  double t = 0.0;
  static constexpr double kPeriod = 0.01;

  LoopRig(RobotModel robot, std::vector<GaitSpec> gaits)
      : model(std::move(robot)), bus(model), loop(model, std::move(gaits), bus) {
    loop.start(t);
  }
  LoopRig(RobotModel robot, std::vector<GaitSpec> gaits, std::vector<SequenceSpec> sequences,
          bool teach_slot = false)
      : model(std::move(robot)),
        bus(model),
        loop(model, std::move(gaits), std::move(sequences), bus, LoopConfig{}, teach_slot) {
    loop.start(t);
  }

  void tick(int n = 1) {
    for (int i = 0; i < n; ++i) {
      t += kPeriod;
      loop.tick(t, kPeriod);
    }
  }
  void send(const Command& c) { REQUIRE(loop.submit(c)); }
  void arm_and_start(bool held = false) {
    send(command(ActionId::MotionArm));
    tick();
    REQUIRE(loop.state() == MotionState::Armed);
    send(command(ActionId::MotionStart, {}, 0.0, held));
    tick();
    REQUIRE(loop.state() == MotionState::Running);
  }
  const sim::SimulatedServo& servo(std::uint8_t id) { return *bus.chain().servo(id); }
  std::vector<double> goals() const { return {loop.goal_deg().begin(), loop.goal_deg().end()}; }
  std::vector<double> desired() const {
    return {loop.last_snapshot().desired_deg.begin(), loop.last_snapshot().desired_deg.end()};
  }
};

}  // namespace snake::test
