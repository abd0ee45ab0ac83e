#pragma once

#include <string>
#include <string_view>

#include "snake/config/loaded.hpp"
#include "snake/model/robot_model.hpp"

namespace snake {

/// Loads a robot profile (robots/*.toml) strictly: unknown keys, wrong types, out-of-range values
/// and duplicate servo ids are all reported, each at its line and column.
Loaded<RobotModel> load_robot_file(const std::string& path);
Loaded<RobotModel> load_robot_text(std::string_view text, const std::string& path);

}  // namespace snake
