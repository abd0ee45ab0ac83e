#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/protocol1_bus.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/sim/servo_chain.hpp"

namespace snake {

/// How the dry run's servos start and what goes wrong with them.
struct SimBusOptions {
  std::uint64_t seed = 1;
  /// Servos power on within this many degrees of straight (seeded), so that arming visibly
  /// holds a pose that is not the zero pose. With `locomotion`, only the lateral modules: the
  /// vertical ones power on straight, as a limp body lying on the floor has them.
  double initial_spread_deg = 5.0;
  /// Return Delay Time the simulated servos start with (2 us units): 0, as a tuned robot has.
  std::uint8_t return_delay_2us = 0;
  sim::ChainFaults faults;
  std::vector<std::uint8_t> overheat_ids;  ///< servos forced to overheat from the start
  /// The locomotion model (kinematics/locomotion.hpp): where the body goes and what each joint
  /// holds, the loads feeding the servos' current and heat. Off: servos without a body (their
  /// currents have no gravity term), world() is nullptr.
  bool locomotion = true;
  /// The ground's friction; nothing: the robot profile's.
  std::optional<double> friction_along;
  std::optional<double> friction_across;
  /// Multiplies the servos' I^2 R heating (1: as modelled), so that the derating and the thermal
  /// stop can be rehearsed in minutes rather than an hour (--sim-heat-scale).
  double heat_scale = 1.0;
  /// The air temperature the servos start at and cool towards, deg C (--sim-ambient-c).
  double ambient_c = 28.0;
};

/// The dry run: simulated servos of the profile's model in process behind the real Dynamixel code
/// path; every ServoBus call goes to that DynamixelBus (no shortcut around the bytes). With
/// SimBusOptions::locomotion, a body on the ground too: the locomotion model steps (at most
/// 100 Hz) on the joint angles the simulated servos actually reach, and each joint's load torque
/// becomes its servo's load current (through the model's torque constant, stall torque over
/// stall current), which heats it. The
/// DynamixelBus talks bytes, through a loopback, to a SimulatedServoChain; time is virtual,
/// driven by the caller's clock plus the wire time of each transaction, so that a run is
/// deterministic under its seed and never waits. A robot whose protocol_version is 1.0 gets a
/// Protocol1Bus in front of servos that speak Protocol 1.0 instead. Called from the control
/// thread only.
class SimBus : public ServoBus {
 public:
  explicit SimBus(const RobotModel& robot, SimBusOptions options = {});
  /// Servos exactly as `chain` says (other models, firmware, ids than the robot profile's), for
  /// tests of the scan and of the fallbacks.
  SimBus(const RobotModel& robot, sim::ChainConfig chain, DynamixelBusOptions bus = {});

  /// The chain SimBus(robot, options) builds: one servo per module, as the profile says.
  static sim::ChainConfig chain_config(const RobotModel& robot, const SimBusOptions& options);
  ~SimBus() override;

  ScanReport open() override { return bus_->open(); }
  BusResult configure() override { return bus_->configure(); }
  BusResult set_torque(bool on) override { return bus_->set_torque(on); }
  BusResult write_goals(std::span<const double> goal_deg) override {
    return bus_->write_goals(goal_deg);
  }
  BusResult read_feedback(double now_s) override;
  CycleResult cycle(std::span<const double> goal_deg, double now_s) override;
  std::span<const ServoFeedback> feedback() const override { return bus_->feedback(); }
  BusResult reboot(std::size_t module) override { return bus_->reboot(module); }
  bool start_reboot(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_reboot(double now_s) override;
  std::optional<std::size_t> rebooting() const override { return bus_->rebooting(); }
  BusResult ping(std::size_t module, PingReply& reply) override {
    return bus_->ping(module, reply);
  }
  BusResult set_led(std::size_t module, bool on) override { return bus_->set_led(module, on); }
  BusResult set_servo_torque(std::size_t module, bool on) override {
    return bus_->set_servo_torque(module, on);
  }
  bool start_inspect(std::size_t module, double now_s, std::string& why) override;
  std::optional<BusResult> step_inspect(double now_s, ServoDetails& details) override;
  BusResult set_bus_watchdog(double timeout_s) override {
    return bus_->set_bus_watchdog(timeout_s);
  }
  const ScanReport& last_scan() const override { return bus_->last_scan(); }
  bool try_reconnect(double now_s) override;
  void close() override { bus_->close(); }
  BusHealth health() const override { return bus_->health(); }
  std::string describe() const override;
  std::string feedback_plan() const override { return bus_->feedback_plan(); }
  bool simulated() const override { return true; }
  /// The locomotion model's newest sample (SimBusOptions::locomotion), else nullptr.
  const WorldSample* world() const override;

  /// The Protocol 2.0 bus in front of the simulated servos; throws std::logic_error on a
  /// Protocol 1.0 robot (see protocol1()).
  DynamixelBus& dynamixel();
  /// The Protocol 1.0 bus in front of the simulated servos, or nullptr on a Protocol 2.0 robot.
  Protocol1Bus* protocol1() { return protocol1_; }
  /// The simulated servos, for fault injection and tests.
  sim::SimulatedServoChain& chain() { return *chain_; }
  /// Unplugs (false) or re-plugs (true) the simulated adapter.
  void set_plugged_in(bool plugged);
  /// The virtual clock: the latest tick time plus the wire time spent since.
  double now_s() const { return clock_->now_s; }

 private:
  struct VirtualClock {
    double now_s = 0.0;
  };
  class Loopback;
  struct World;  // the locomotion model and what feeds it (sim_world.cpp)
  /// Brings the virtual clock and the servos' physics up to the caller's tick time, and the
  /// locomotion model with them.
  void catch_up(double now_s);
  void start_world(const SimBusOptions& options);
  void step_world();

  const RobotModel& robot_;
  std::unique_ptr<VirtualClock> clock_;
  std::unique_ptr<sim::SimulatedServoChain> chain_;
  std::unique_ptr<bool> plugged_;
  std::unique_ptr<ServoBus> bus_;  // the DynamixelBus or the Protocol1Bus below
  DynamixelBus* dynamixel_ = nullptr;
  Protocol1Bus* protocol1_ = nullptr;
  std::unique_ptr<World> world_;  // nullptr without the locomotion model
};

}  // namespace snake
