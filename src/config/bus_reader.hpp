// Reads a robot profile's bus or buses: one [bus] table, or [[bus]] tables each with its modules.
#pragma once

// Private to the config module.

#include <optional>
#include <string>

#include "snake/core/diagnostic.hpp"
#include "snake/model/robot_model.hpp"
#include "snake/model/servo_model.hpp"
#include "toml_reader.hpp"

namespace snake::config {

/// Reads the top level's `bus`: either one `[bus]` table (protocol, baud, optional port: one bus
/// carrying every module) or an array `[[bus]]` (port, baud, protocol, modules: the module
/// indices each carries, integers and "a-b" ranges). Fills robot.buses, and robot.baud and
/// robot.protocol_version from the first bus. Call after robot.modules is read: it checks that
/// every module is on exactly one bus and that servo ids are unique on each bus. `module_tables`
/// is the profile's [[module]] array (for locating those errors; nullptr when absent) and
/// `servo` the servo model, when known, whose protocol each bus must speak.
void read_buses(TableReader& root, RobotModel& robot, const toml::array* module_tables,
                const std::optional<ServoModelInfo>& servo, Diagnostics& diags,
                const std::string& path);

/// `baud`: one of the rates Dynamixel X-series servos support (9600 ... 4500000), else an error
/// at the value listing them. Read by the profile's [[bus]] tables and the user's config.toml.
std::optional<int> read_baud(TableReader& r, bool required = true);

}  // namespace snake::config
