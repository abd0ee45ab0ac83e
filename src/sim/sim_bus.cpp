// SimBus, the dry run: a DynamixelBus over a virtual-time loopback to a simulated servo chain.
#include "snake/sim/sim_bus.hpp"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <string>

#include "sim_world.hpp"
#include "snake/model/servo_model.hpp"

#include "snake/bus/xseries_units.hpp"

namespace snake {

/// The wire between the DynamixelBus and the simulated servos: what is written reaches the chain
/// after its wire time, and a read waits (in virtual time) for the next reply or the timeout.
class SimBus::Loopback : public Transport {
 public:
  Loopback(sim::SimulatedServoChain& chain, VirtualClock& clock, const bool& plugged)
      : chain_(chain), clock_(clock), plugged_(plugged) {}

  TransportStatus write(std::span<const std::uint8_t> bytes) override {
    if (!plugged_) return TransportStatus::Disconnected;
    clock_.now_s += chain_.wire_time_s(bytes.size());
    chain_.feed(bytes, clock_.now_s);
    return TransportStatus::Ok;
  }

  TransportStatus read(std::span<std::uint8_t> buffer, std::chrono::microseconds timeout,
                       std::size_t& received) override {
    received = 0;
    if (!plugged_) return TransportStatus::Disconnected;
    if (pending_.empty()) {
      const double deadline = clock_.now_s + static_cast<double>(timeout.count()) * 1e-6;
      const std::optional<double> next = chain_.next_ready_s();
      if (!next || *next > deadline) {
        clock_.now_s = deadline;
        return TransportStatus::Timeout;
      }
      clock_.now_s = std::max(clock_.now_s, *next);
      chain_.pop_ready(clock_.now_s, pending_);
    }
    received = std::min(buffer.size(), pending_.size());
    std::copy_n(pending_.begin(), received, buffer.begin());
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(received));
    return TransportStatus::Ok;
  }

  void discard_input() override {
    pending_.clear();
    chain_.pop_ready(clock_.now_s, pending_);
    pending_.clear();
  }

  int baud() const override { return chain_.baud_bps(); }
  std::string describe() const override { return "simulated bus"; }

 private:
  sim::SimulatedServoChain& chain_;
  VirtualClock& clock_;
  const bool& plugged_;
  std::vector<std::uint8_t> pending_;
};

sim::ChainConfig SimBus::chain_config(const RobotModel& robot, const SimBusOptions& options) {
  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> spread(-options.initial_spread_deg,
                                                options.initial_spread_deg);
  sim::ChainConfig config;
  config.baud_bps = robot.baud;
  config.protocol_version = robot.protocol_version;
  config.seed = options.seed;
  config.faults = options.faults;
  // The profile's model, whatever it is: never a silent stand-in (a profile may only name models
  // of the table, so nullptr means a RobotModel built by hand with a typo).
  const ServoModelInfo* model = servo_model_named(robot.servo_model);
  if (model == nullptr) {
    throw std::invalid_argument("SimBus: servo model '" + robot.servo_model +
                                "' is not in the servo-model table");
  }
  for (std::size_t n = 0; n < robot.module_count(); ++n) {
    sim::SimulatedServoConfig servo;
    servo.id = static_cast<std::uint8_t>(robot.modules[n].servo_id);
    servo.model = model->name;
    servo.return_delay_2us = options.return_delay_2us;
    servo.ambient_c = options.ambient_c;
    servo.heat_scale = options.heat_scale;
    // With a body on the ground, the vertical modules power on straight: a limp snake lies flat
    // on the floor (gravity settles its vertical joints), only its lateral joints lie anywhere.
    // Held bent, a rigid crooked body would rest on a few points and its joints carry bridging
    // loads of more than an ampere that a real body, settled, never carries.
    const double drawn = spread(rng);
    const bool flat =
        options.locomotion && robot.axis_of(n, Orientation::Upright) == Axis::Vertical;
    const double joint = flat ? 0.0 : drawn;
    servo.initial_position_ticks =
        static_cast<std::int32_t>(xunits::goal_ticks(robot.joint_to_servo_deg(n, joint)));
    config.servos.push_back(servo);
  }
  return config;
}

SimBus::SimBus(const RobotModel& robot, SimBusOptions options)
    : SimBus(robot, chain_config(robot, options)) {
  for (std::uint8_t id : options.overheat_ids) {
    if (sim::SimulatedServo* s = chain_->servo(id)) s->force_overheat();
  }
  start_world(options);
}

SimBus::SimBus(const RobotModel& robot, sim::ChainConfig chain_config, DynamixelBusOptions bus)
    : robot_(robot),
      clock_(std::make_unique<VirtualClock>()),
      chain_(std::make_unique<sim::SimulatedServoChain>(std::move(chain_config))),
      plugged_(std::make_unique<bool>(true)) {
  VirtualClock& clock = *clock_;
  sim::SimulatedServoChain& chain = *chain_;
  const bool& plugged = *plugged_;
  TransportOpener opener = [&chain, &clock,
                            &plugged](std::string& error) -> std::unique_ptr<Transport> {
    if (!plugged) {
      error = "the simulated adapter is unplugged";
      return nullptr;
    }
    return std::make_unique<Loopback>(chain, clock, plugged);
  };
  BusClock bus_clock = [&clock] { return clock.now_s; };
  if (chain.protocol_version() == 1.0) {
    auto p1 = std::make_unique<Protocol1Bus>(robot, std::move(opener), std::move(bus_clock), bus);
    protocol1_ = p1.get();
    bus_ = std::move(p1);
  } else {
    auto p2 = std::make_unique<DynamixelBus>(robot, std::move(opener), std::move(bus_clock), bus);
    dynamixel_ = p2.get();
    bus_ = std::move(p2);
  }
}

DynamixelBus& SimBus::dynamixel() {
  if (dynamixel_ == nullptr) {
    throw std::logic_error("SimBus::dynamixel(): this dry run speaks Protocol 1.0");
  }
  return *dynamixel_;
}

void SimBus::catch_up(double now_s) {
  // The caller's tick time leads; wire time spent in a transaction only ever adds to it.
  clock_->now_s = std::max(clock_->now_s, now_s);
  chain_->advance(clock_->now_s);
  if (world_) step_world();
}

BusResult SimBus::read_feedback(double now_s) {
  catch_up(now_s);
  return bus_->read_feedback(now_s);
}

CycleResult SimBus::cycle(std::span<const double> goal_deg, double now_s) {
  catch_up(now_s);
  return bus_->cycle(goal_deg, now_s);
}

bool SimBus::start_reboot(std::size_t module, double now_s, std::string& why) {
  catch_up(now_s);
  return bus_->start_reboot(module, now_s, why);
}

std::optional<BusResult> SimBus::step_reboot(double now_s) {
  catch_up(now_s);
  return bus_->step_reboot(now_s);
}

bool SimBus::start_inspect(std::size_t module, double now_s, std::string& why) {
  catch_up(now_s);
  return bus_->start_inspect(module, now_s, why);
}

std::optional<BusResult> SimBus::step_inspect(double now_s, ServoDetails& details) {
  catch_up(now_s);
  return bus_->step_inspect(now_s, details);
}

bool SimBus::try_reconnect(double now_s) {
  catch_up(now_s);
  return bus_->try_reconnect(now_s);
}

SimBus::~SimBus() = default;

std::string SimBus::describe() const {
  return "DRY RUN: " + std::to_string(robot_.module_count()) + " simulated servos";
}

void SimBus::set_plugged_in(bool plugged) {
  *plugged_ = plugged;
}

}  // namespace snake
