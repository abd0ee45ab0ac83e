// The servo bus snake-console drives: real servos (or the emulator) on the ports given, one
// driver per bus of the profile and its protocol, or the dry run's simulated servos.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "snake/bus/servo_bus.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/sim/sim_bus.hpp"

namespace snake::app {

/// Where each bus of `robot` is: the ports given on the command line (`--port`, once per bus in
/// the profile's order), else the port a `[[bus]]` names. Empty with `error` when a bus has
/// neither, or more ports are given than the profile has buses.
std::vector<std::string> bus_ports(const RobotModel& robot, const std::vector<std::string>& given,
                                   std::string& error);

/// Real servos on `ports` (one per bus of robot.bus_layout()): a DynamixelBus or a
/// Protocol1Bus per bus, as its protocol says; several buses run together in a MultiBus, each
/// on a worker thread. `robot` must outlive the bus.
std::unique_ptr<ServoBus> make_serial_bus(const RobotModel& robot,
                                          const std::vector<std::string>& ports,
                                          bool fix_return_delay);

/// The dry run: one SimBus, or a SplitSimBus for a robot over several buses (a SimBus per bus
/// behind a MultiBus, one body on the ground over all of them).
std::unique_ptr<ServoBus> make_dry_run_bus(const RobotModel& robot, const SimBusOptions& options);

}  // namespace snake::app
