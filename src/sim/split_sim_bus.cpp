// SplitSimBus, the dry run of a robot over several buses: a SimBus per bus behind a MultiBus,
// and one body on the ground over all of them.
#include "snake/sim/split_sim_bus.hpp"

#include "sim_world.hpp"
#include "snake/bus/xseries_units.hpp"

namespace snake {

SplitSimBus::SplitSimBus(const RobotModel& robot, SimBusOptions options) : robot_(robot) {
  const std::vector<BusSpec> layout = robot.bus_layout();
  std::vector<std::unique_ptr<ServoBus>> buses;
  for (std::size_t k = 0; k < layout.size(); ++k) {
    part_models_.push_back(std::make_unique<RobotModel>(robot.part_for_bus(layout[k])));
    const RobotModel& part = *part_models_.back();
    SimBusOptions own = options;
    own.seed = options.seed + 1000003 * k;
    own.locomotion = false;  // the body is the whole robot's, below
    sim::ChainConfig chain = SimBus::chain_config(part, own);
    // As SimBus does with a body: the vertical modules power on straight (a limp snake lies flat);
    // which are vertical is the whole robot's numbering, not the part's.
    for (std::size_t i = 0; options.locomotion && i < part.module_count(); ++i) {
      if (robot.axis_of(layout[k].modules[i], Orientation::Upright) == Axis::Vertical) {
        chain.servos[i].initial_position_ticks =
            static_cast<std::int32_t>(xunits::goal_ticks(part.joint_to_servo_deg(i, 0.0)));
      }
    }
    auto bus = std::make_unique<SimBus>(part, std::move(chain));
    for (std::uint8_t id : options.overheat_ids) {
      if (sim::SimulatedServo* s = bus->chain().servo(id)) s->force_overheat();
    }
    parts_.push_back(bus.get());
    buses.push_back(std::move(bus));
  }
  MultiBusOptions multi;
  multi.parallel = false;  // virtual time: deterministic, nothing to wait for
  multi_ = std::make_unique<MultiBus>(robot, std::move(buses), multi);
  if (options.locomotion) {
    std::vector<sim::SimulatedServo*> servos(robot.module_count(), nullptr);
    for (std::size_t k = 0; k < layout.size(); ++k) {
      const std::span<sim::SimulatedServo> own = parts_[k]->chain().servos();
      for (std::size_t i = 0; i < layout[k].modules.size() && i < own.size(); ++i) {
        servos[layout[k].modules[i]] = &own[i];
      }
    }
    body_ = std::make_unique<GroundBody>(robot, options, std::move(servos));
  }
}

SplitSimBus::~SplitSimBus() = default;

void SplitSimBus::step_body(double now_s) {
  if (body_) body_->step(now_s);
}

BusResult SplitSimBus::read_feedback(double now_s) {
  BusResult r = multi_->read_feedback(now_s);
  step_body(now_s);
  return r;
}

CycleResult SplitSimBus::cycle(std::span<const double> goal_deg, double now_s) {
  CycleResult r = multi_->cycle(goal_deg, now_s);
  step_body(now_s);
  return r;
}

std::string SplitSimBus::describe() const {
  return "DRY RUN: " + std::to_string(robot_.module_count()) + " simulated servos on " +
         std::to_string(parts_.size()) + " buses";
}

const WorldSample* SplitSimBus::world() const {
  return body_ ? &body_->sample() : nullptr;
}

}  // namespace snake
