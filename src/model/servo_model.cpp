// The servo-model table: one entry per Dynamixel model the console knows (e-manual figures).
#include "snake/model/servo_model.hpp"

#include <array>

namespace snake {

namespace {

/// The facts that differ between the X-series models; everything else is the X-series default.
struct Entry {
  std::string_view name;
  std::uint16_t number;
  std::uint8_t temperature_limit_c;
  std::uint16_t min_voltage;  // 0.1 V: the voltage limits' range and factory values
  std::uint16_t max_voltage;
  bool current_sensor;
  std::uint16_t current_limit;   // current units; the Current Limit range top too
  std::uint32_t velocity_limit;  // velocity units
  double no_load_rpm;
  double stall_current_ma;
  double stall_torque_nm;
  std::uint16_t velocity_i_gain;
  std::uint16_t velocity_p_gain;
  std::uint16_t position_p_gain;
  std::uint32_t operating_modes;
};

constexpr std::uint32_t kXmModes = operating_mode_bit(0) | operating_mode_bit(1) |
                                   operating_mode_bit(3) | operating_mode_bit(4) |
                                   operating_mode_bit(5) | operating_mode_bit(16);
constexpr std::uint32_t kXlModes =
    operating_mode_bit(1) | operating_mode_bit(3) | operating_mode_bit(4) | operating_mode_bit(16);

// In the order robot-profile diagnostics list them.
constexpr std::array<Entry, 4> kEntries{{
    {"xm430-w350", 1020, 80, 95, 160, true, 1193, 200, 46.0, 2300.0, 4.1, 1920, 100, 800, kXmModes},
    {"xm430-w210", 1030, 80, 95, 160, true, 1193, 330, 77.0, 2300.0, 3.0, 1920, 100, 800, kXmModes},
    {"xm540-w270", 1120, 80, 95, 160, true, 2047, 128, 30.0, 4400.0, 10.6, 1920, 100, 800,
     kXmModes},
    {"xl430-w250", 1060, 72, 60, 140, false, 0, 265, 57.0, 1400.0, 1.5, 1000, 100, 640, kXlModes},
}};

ServoModelInfo make(const Entry& e) {
  ServoModelInfo m;
  m.name = e.name;
  m.model_number = e.number;
  if (!e.current_sensor) {
    m.items.current_limit = {m.items.current_limit.address, 0};
    m.items.goal_current = {m.items.goal_current.address, 0};
    m.units.current_ma_per_unit = 0.0;
  }
  m.ranges.present_current_abs_max = e.current_sensor ? e.current_limit : 1000;  // 100.0 %
  m.ranges.voltage_limit_min = e.min_voltage;
  m.ranges.voltage_limit_max = e.max_voltage;
  m.factory.temperature_limit_c = e.temperature_limit_c;
  m.factory.max_voltage_limit = e.max_voltage;
  m.factory.min_voltage_limit = e.min_voltage;
  m.factory.current_limit = e.current_sensor ? e.current_limit : 0;
  m.factory.velocity_limit = e.velocity_limit;
  m.factory.velocity_i_gain = e.velocity_i_gain;
  m.factory.velocity_p_gain = e.velocity_p_gain;
  m.factory.position_p_gain = e.position_p_gain;
  m.features.operating_modes = e.operating_modes;
  m.motor.no_load_rpm = e.no_load_rpm;
  m.motor.stall_current_ma = e.stall_current_ma;
  m.motor.stall_torque_nm = e.stall_torque_nm;

  m.firmware_temperature_limit_c = e.temperature_limit_c;
  m.has_current_sensor = e.current_sensor;
  m.max_current_ma = e.current_sensor ? e.current_limit * m.units.current_ma_per_unit : 0.0;
  m.no_load_speed_deg_s = e.no_load_rpm * 6.0;
  return m;
}

std::vector<ServoModelInfo> build() {
  std::vector<ServoModelInfo> models;
  for (const Entry& e : kEntries) models.push_back(make(e));
  return models;
}

}  // namespace

const std::vector<ServoModelInfo>& known_servo_models() {
  static const std::vector<ServoModelInfo> models = build();
  return models;
}

std::span<const ServoModelInfo> servo_models() {
  return known_servo_models();
}

const ServoModelInfo* servo_model_named(std::string_view name) {
  for (const ServoModelInfo& m : known_servo_models()) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const ServoModelInfo* servo_model_numbered(std::uint16_t model_number) {
  for (const ServoModelInfo& m : known_servo_models()) {
    if (m.model_number == model_number) return &m;
  }
  return nullptr;
}

std::optional<ServoModelInfo> find_servo_model(std::string_view name) {
  if (const ServoModelInfo* m = servo_model_named(name)) return *m;
  return std::nullopt;
}

const ServoModelInfo& default_servo_model() {
  return known_servo_models().front();
}

}  // namespace snake
