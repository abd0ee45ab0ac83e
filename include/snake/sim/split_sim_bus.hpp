#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snake/bus/multi_bus.hpp"
#include "snake/bus/servo_bus.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake {

class GroundBody;

/// The dry run of a robot over several buses (a profile's `[[bus]]`): a SimBus per bus behind a
/// MultiBus, run one after another on the caller's virtual clock (deterministic), so that the
/// rehearsal goes through the same split as the robot; and, with SimBusOptions::locomotion, one
/// body on the ground over every bus's servos (a part's own body would be half a snake). Each
/// bus's servos are seeded apart; faults name servo ids, on every bus that has them. Called from
/// the control thread only.
class SplitSimBus : public ServoBus {
 public:
  SplitSimBus(const RobotModel& robot, SimBusOptions options = {});
  ~SplitSimBus() override;

  ScanReport open() override { return multi_->open(); }
  BusResult configure() override { return multi_->configure(); }
  BusResult set_torque(bool on) override { return multi_->set_torque(on); }
  BusResult write_goals(std::span<const double> goal_deg) override {
    return multi_->write_goals(goal_deg);
  }
  BusResult read_feedback(double now_s) override;
  CycleResult cycle(std::span<const double> goal_deg, double now_s) override;
  std::span<const ServoFeedback> feedback() const override { return multi_->feedback(); }
  BusResult reboot(std::size_t module) override { return multi_->reboot(module); }
  bool start_reboot(std::size_t module, double now_s, std::string& why) override {
    return multi_->start_reboot(module, now_s, why);
  }
  std::optional<BusResult> step_reboot(double now_s) override { return multi_->step_reboot(now_s); }
  std::optional<std::size_t> rebooting() const override { return multi_->rebooting(); }
  BusResult ping(std::size_t module, PingReply& reply) override {
    return multi_->ping(module, reply);
  }
  BusResult set_led(std::size_t module, bool on) override { return multi_->set_led(module, on); }
  BusResult set_servo_torque(std::size_t module, bool on) override {
    return multi_->set_servo_torque(module, on);
  }
  bool start_inspect(std::size_t module, double now_s, std::string& why) override {
    return multi_->start_inspect(module, now_s, why);
  }
  std::optional<BusResult> step_inspect(double now_s, ServoDetails& details) override {
    return multi_->step_inspect(now_s, details);
  }
  BusResult set_bus_watchdog(double timeout_s) override {
    return multi_->set_bus_watchdog(timeout_s);
  }
  bool try_reconnect(double now_s) override { return multi_->try_reconnect(now_s); }
  const ScanReport& last_scan() const override { return multi_->last_scan(); }
  void close() override { multi_->close(); }
  BusHealth health() const override { return multi_->health(); }
  std::string describe() const override;
  std::string feedback_plan() const override { return multi_->feedback_plan(); }
  bool simulated() const override { return true; }
  /// The body over every bus's servos (SimBusOptions::locomotion), else nullptr.
  const WorldSample* world() const override;

  /// Bus `k`'s dry run (robot.bus_layout() order), for fault injection and tests.
  SimBus& part(std::size_t k) { return *parts_.at(k); }
  std::size_t part_count() const { return parts_.size(); }

 private:
  void step_body(double now_s);

  const RobotModel& robot_;
  std::vector<std::unique_ptr<RobotModel>> part_models_;  // outlive the parts
  std::vector<SimBus*> parts_;                            // owned by multi_
  std::unique_ptr<MultiBus> multi_;
  std::unique_ptr<GroundBody> body_;  // nullptr without the locomotion model
};

}  // namespace snake
