// The servo bus snake-console drives: a driver per bus of the profile, by protocol and port.
#include "bus_factory.hpp"

#include <algorithm>

#include "snake/bus/dynamixel_bus.hpp"
#include "snake/bus/multi_bus.hpp"
#include "snake/bus/protocol1_bus.hpp"
#include "snake/core/process_clock.hpp"
#include "snake/serial/open_transport.hpp"
#include "snake/sim/split_sim_bus.hpp"

namespace snake::app {
namespace {

/// One bus's driver on `port`, by the protocol of `part` (its robot seen from that bus).
std::unique_ptr<ServoBus> make_part(const RobotModel& part, const std::string& port,
                                    bool fix_return_delay) {
  const int baud = part.baud;
  DynamixelBusOptions options;
  options.fix_return_delay = fix_return_delay;
  TransportOpener opener = [port, baud](std::string& error) -> std::unique_ptr<Transport> {
    OpenResult<Transport> opened = open_transport(port, baud);
    if (!opened) error = opened.error.message;
    return std::move(opened.transport);
  };
  // The process's one clock: the loop's time base too, so reply deadlines and readings agree.
  if (part.protocol_version < 1.5) {
    return std::make_unique<Protocol1Bus>(part, std::move(opener), &process_seconds, options);
  }
  return std::make_unique<DynamixelBus>(part, std::move(opener), &process_seconds, options);
}

/// The wire time of the slowest bus's cycle at its worst (126..146 read, SYNC_WRITE of goals).
double slowest_cycle_wire_s(const std::vector<BusSpec>& layout) {
  double slowest = 0.0;
  for (const BusSpec& bus : layout) {
    const double n = static_cast<double>(bus.modules.size());
    const double bytes = (14 + 5 * n) + (14 + n) + (8 + 25 * n);
    slowest = std::max(slowest, bytes * 10.0 / static_cast<double>(std::max(bus.baud, 1)));
  }
  return slowest;
}

}  // namespace

std::vector<std::string> bus_ports(const RobotModel& robot, const std::vector<std::string>& given,
                                   std::string& error) {
  const std::vector<BusSpec> layout = robot.bus_layout();
  if (given.size() > layout.size()) {
    error = std::to_string(given.size()) + " --port given, but " + robot.name + " has " +
            std::to_string(layout.size()) + (layout.size() == 1 ? " bus" : " buses");
    return {};
  }
  std::vector<std::string> ports;
  for (std::size_t k = 0; k < layout.size(); ++k) {
    const std::string& port = k < given.size() ? given[k] : layout[k].port;
    if (port.empty()) {
      error = "bus " + std::to_string(k + 1) + " of " + robot.name +
              " has no port: give --port once per bus (in the profile's order) or set 'port' "
              "in its [[bus]]";
      return {};
    }
    ports.push_back(port);
  }
  return ports;
}

std::unique_ptr<ServoBus> make_serial_bus(const RobotModel& robot,
                                          const std::vector<std::string>& ports,
                                          bool fix_return_delay) {
  const std::vector<BusSpec> layout = robot.bus_layout();
  if (layout.size() == 1) return make_part(robot, ports.at(0), fix_return_delay);
  MultiBusOptions options;
  options.parallel = true;
  options.deadline_s = MultiBusOptions::deadline_for(slowest_cycle_wire_s(layout));
  return std::make_unique<MultiBus>(
      robot,
      [&ports, fix_return_delay](const RobotModel& part, std::size_t bus) {
        return make_part(part, ports.at(bus), fix_return_delay);
      },
      options);
}

std::unique_ptr<ServoBus> make_dry_run_bus(const RobotModel& robot, const SimBusOptions& options) {
  if (robot.bus_layout().size() == 1) return std::make_unique<SimBus>(robot, options);
  return std::make_unique<SplitSimBus>(robot, options);
}

}  // namespace snake::app
