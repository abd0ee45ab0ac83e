// Loads robots/*.toml into a RobotModel, every problem reported at path:line:col.
#include "snake/config/robot_loader.hpp"

#include <cmath>
#include <limits>

#include "bus_reader.hpp"
#include "friction_reader.hpp"
#include "snake/model/servo_model.hpp"
#include "toml_reader.hpp"

namespace snake {
namespace {

using config::TableReader;

std::vector<std::string> servo_model_names() {
  std::vector<std::string> names;
  for (const ServoModelInfo& m : known_servo_models()) names.emplace_back(m.name);
  return names;
}

/// [servo]; returns the servo model when it is a known one (the buses must speak its protocol).
std::optional<ServoModelInfo> read_servo(TableReader& root, RobotModel& robot, Diagnostics& diags,
                                         const std::string& path) {
  const toml::table* t = root.table("servo", true);
  if (t == nullptr) return std::nullopt;
  TableReader r(*t, "[servo]", path, diags);
  const auto model = r.choice("model", true, servo_model_names());
  const auto info = model ? find_servo_model(*model) : std::nullopt;
  if (model) robot.servo_model = *model;
  const double firmware_limit = info ? info->firmware_temperature_limit_c : 100.0;
  if (auto v = r.number("temperature_limit_c", true, 20.0, 100.0)) {
    robot.temperature_limit_c = *v;
    // The console must stop the gait before the firmware cuts torque (at its own limit).
    if (*v > firmware_limit) {
      r.error_at(*t->get("temperature_limit_c"), "'temperature_limit_c' in [servo] is " +
                                                     config::format_number(*v) + " C, above the " +
                                                     *model + " firmware limit of " +
                                                     config::format_number(firmware_limit) + " C");
    }
  }
  const double max_current = info && info->has_current_sensor ? info->max_current_ma : 1e5;
  if (auto v = r.number("current_limit_ma", true, 1.0, max_current)) robot.current_limit_ma = *v;
  r.finish();
  return info;
}

/// [ground]: the modules' friction on the reference floor (a terrain file replaces it in the dry
/// run). Optional, as is each key: the RobotModel defaults (0.5, isotropic) stand.
void read_ground(TableReader& root, RobotModel& robot, Diagnostics& diags,
                 const std::string& path) {
  const toml::table* t = root.table("ground", false);
  if (t == nullptr) return;
  TableReader r(*t, "[ground]", path, diags);
  if (auto v = config::read_friction(r, "friction_along", false)) robot.friction_along = *v;
  if (auto v = config::read_friction(r, "friction_across", false)) robot.friction_across = *v;
  r.finish();
}

/// [[module]]; returns the array (for locating the bus checks' errors). Servo ids are checked
/// per bus (read_buses): two buses may reuse them.
const toml::array* read_modules(TableReader& root, RobotModel& robot, Diagnostics& diags,
                                const std::string& path) {
  const toml::array* modules = root.table_array("module", true);
  if (modules == nullptr) return nullptr;
  // One SYNC_WRITE of 4-byte goals (14 + 5 per servo bytes) must fit a 1024-byte packet.
  if (modules->size() > 202) {
    root.error(
        "a robot has at most 202 modules: one Dynamixel SYNC_WRITE carries at most 202 "
        "goals");
  }
  std::size_t index = 0;
  for (const toml::node& node : *modules) {
    const toml::table& t = *node.as_table();
    TableReader r(t, "[[module]] #" + std::to_string(index), path, diags);
    ModuleSpec m;
    if (auto id = r.integer("id", true, 0, 252)) m.servo_id = static_cast<int>(*id);
    if (auto v = r.number("zero_offset_deg", true, -180.0, 180.0)) m.zero_offset_deg = *v;
    if (auto v = r.integer("direction", true, -1, 1)) {
      if (*v == 0) {
        r.error_at(*t.get("direction"), "'direction' in " + r.context() + " must be 1 or -1");
      }
      m.direction = *v < 0 ? -1 : 1;
    }
    const auto min_deg = r.number("min_deg", false, -180.0, 180.0);
    const auto max_deg = r.number("max_deg", false, -180.0, 180.0);
    // Per-module limits are optional: NaN stands for "the robot-wide limit", filled in once known.
    m.min_deg = min_deg.value_or(std::numeric_limits<double>::quiet_NaN());
    m.max_deg = max_deg.value_or(std::numeric_limits<double>::quiet_NaN());
    if (min_deg && max_deg && !(*min_deg < *max_deg)) {
      r.error_at(*t.get("min_deg"), "'min_deg' must be below 'max_deg' in " + r.context());
    }
    r.finish();
    robot.modules.push_back(m);
    ++index;
  }
  return modules;
}

}  // namespace

Loaded<RobotModel> load_robot_text(std::string_view text, const std::string& path) {
  Loaded<RobotModel> out;
  auto doc = config::parse_toml(text, path, out.diagnostics);
  if (!doc) return out;

  RobotModel robot;
  robot.source_path = path;
  Diagnostics& diags = out.diagnostics;
  TableReader r(*doc, "the top level", path, diags);
  r.integer("schema", true, 1, 1);
  if (auto v = r.string("name", true)) robot.name = *v;
  if (auto v = r.string("description", true)) robot.description = *v;
  if (auto v = r.choice("even_modules", true, {"vertical", "lateral"})) {
    robot.even_module_axis = *v == "vertical" ? Axis::Vertical : Axis::Lateral;
  }
  const auto length_mm = r.number("module_length_mm", true, 10.0, 1000.0);
  if (length_mm) robot.module_length_m = *length_mm / 1e3;
  // Optional (the RobotModel default stands). The locomotion model treats a module as a round
  // shell sampled at points along its axis, which describes a module no wider than it is long:
  // a radius above half the length is a disc the model does not describe, and most often the
  // diameter written where the radius belongs.
  if (auto v = r.number("module_radius_mm", false, 5.0, 500.0)) {
    if (length_mm && *v > *length_mm / 2.0) {
      r.error_at(*doc->get("module_radius_mm"),
                 "'module_radius_mm' is " + config::format_number(*v) +
                     " mm, more than half of module_length_mm (" +
                     config::format_number(*length_mm) +
                     " mm): a module is no wider than it is long (is " + config::format_number(*v) +
                     " mm the diameter?)");
    } else {
      robot.module_radius_m = *v / 1e3;
    }
  }
  // The flat bottom a module rests on: no wider than the module itself (its diameter).
  if (auto v = r.number("module_footprint_mm", false, 0.0, 1000.0)) {
    const double diameter_mm = 2e3 * robot.module_radius_m;
    if (*v > diameter_mm) {
      r.error_at(*doc->get("module_footprint_mm"),
                 "'module_footprint_mm' is " + config::format_number(*v) +
                     " mm, wider than the module (" + config::format_number(diameter_mm) +
                     " mm across, twice module_radius_mm)");
    } else {
      robot.module_footprint_m = *v / 1e3;
    }
  }
  if (auto v = r.number("module_mass_kg", true, 0.001, 10.0)) robot.module_mass_kg = *v;
  const auto joint_min = r.number("joint_min_deg", true, -180.0, 180.0);
  const auto joint_max = r.number("joint_max_deg", true, -180.0, 180.0);
  if (joint_min && joint_max && !(*joint_min < *joint_max)) {
    r.error_at(*doc->get("joint_min_deg"), "'joint_min_deg' must be below 'joint_max_deg'");
  }
  if (auto v = r.number("max_joint_speed_deg_s", true, 1.0, 2000.0)) {
    robot.max_joint_speed_deg_s = *v;
  }
  if (auto v = r.number("max_joint_accel_deg_s2", true, 1.0, 1e5)) {
    robot.max_joint_accel_deg_s2 = *v;
  }
  if (auto v = r.choice("stop_policy", true, {"hold", "limp"})) {
    robot.stop_policy = *v == "hold" ? StopPolicy::Hold : StopPolicy::Limp;
  }
  const auto servo = read_servo(r, robot, diags, path);
  read_ground(r, robot, diags, path);
  const toml::array* module_tables = read_modules(r, robot, diags, path);
  config::read_buses(r, robot, module_tables, servo, diags, path);
  r.finish();

  for (ModuleSpec& m : robot.modules) {
    if (std::isnan(m.min_deg)) m.min_deg = joint_min.value_or(-90.0);
    if (std::isnan(m.max_deg)) m.max_deg = joint_max.value_or(90.0);
  }
  config::sort_by_position(diags);
  if (diags.empty()) out.value = std::move(robot);
  return out;
}

Loaded<RobotModel> load_robot_file(const std::string& path) {
  return config::load_file_with<RobotModel>(path, load_robot_text);
}

}  // namespace snake
