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

/// The facts that differ between the Protocol 1.0 models (e-manual, 12 V).
struct Protocol1Entry {
  std::string_view name;
  std::uint16_t number;
  bool ax;  // AX: 1024 positions over 300 deg; MX: 4096 over 360 deg
  std::uint8_t temperature_limit_c;
  std::uint16_t max_voltage;  // 0.1 V; the minimum is 6.0 V on all of them
  std::uint8_t baud_rate_code;
  double no_load_rpm;
  double stall_current_ma;
  double stall_torque_nm;
};

constexpr std::array<Protocol1Entry, 5> kProtocol1Entries{{
    {"ax-12a", 12, true, 70, 140, 1, 59.0, 1500.0, 1.5},
    {"ax-18a", 18, true, 75, 140, 1, 97.0, 2200.0, 1.8},
    {"mx-28", 29, false, 80, 160, 34, 55.0, 1400.0, 2.5},
    {"mx-64", 310, false, 80, 160, 34, 63.0, 4100.0, 6.0},
    {"mx-106", 320, false, 80, 160, 34, 45.0, 5200.0, 8.4},
}};

ServoModelInfo make_protocol1(const Protocol1Entry& e) {
  ServoModelInfo m;
  m.name = e.name;
  m.model_number = e.number;
  m.protocol_version = 1.0;
  m.items = kProtocol1ControlTable;
  if (!e.ax) m.items.indirect_data_1 = m.items.indirect_address_1 = {74, 0};  // MX: up to 73
  m.units.ticks_per_rev = e.ax ? 1024.0 * 360.0 / 300.0 : 4096.0;  // AX: 0.293 deg per unit
  m.units.centre_tick = e.ax ? 512 : 2048;
  m.units.velocity_rpm_per_unit = e.ax ? 0.111 : 0.114;
  m.units.accel_rev_min2_per_unit = 0.0;
  m.units.current_ma_per_unit = 0.0;
  m.units.load_percent_per_unit = 0.1;
  m.units.bus_watchdog_s_per_unit = 0.0;
  m.units.pwm_percent_per_unit = 0.0;
  m.ranges.position_max_ticks = e.ax ? 1023 : 4095;
  m.ranges.extended_position_ticks = m.ranges.position_max_ticks;
  m.ranges.velocity_limit_max = 1023;
  m.ranges.present_current_abs_max = 1023;  // Present Load magnitude, 0.1 %
  m.ranges.voltage_limit_min = 60;
  m.ranges.voltage_limit_max = e.max_voltage;
  m.ranges.temperature_limit_max = 150;
  m.ranges.bus_watchdog_max = 0;
  m.ranges.pwm_limit_max = 0;
  m.ranges.profile_max = 1023;
  m.factory.baud_rate_code = e.baud_rate_code;
  m.factory.operating_mode = 0;
  m.factory.temperature_limit_c = e.temperature_limit_c;
  m.factory.max_voltage_limit = e.max_voltage;
  m.factory.min_voltage_limit = 60;
  m.factory.shutdown = 0x24;  // overload, overheating
  m.features.fast_read_min_firmware = 0;
  m.features.indirect_addressing = false;
  m.features.bus_watchdog = false;
  m.features.operating_modes = 0;
  m.motor.no_load_rpm = e.no_load_rpm;
  m.motor.stall_current_ma = e.stall_current_ma;
  m.motor.stall_torque_nm = e.stall_torque_nm;
  m.firmware_temperature_limit_c = e.temperature_limit_c;
  m.has_current_sensor = false;
  m.max_current_ma = 0.0;
  m.no_load_speed_deg_s = e.no_load_rpm * 6.0;
  return m;
}

std::vector<ServoModelInfo> build() {
  std::vector<ServoModelInfo> models;
  for (const Entry& e : kEntries) models.push_back(make(e));
  for (const Protocol1Entry& e : kProtocol1Entries) models.push_back(make_protocol1(e));
  return models;
}

}  // namespace

namespace {

using Group = InspectItem::Group;
using T = ControlTable;

// The detail view's items, as the e-manual names them.
constexpr std::array kInspectItems{
    InspectItem{"Model Number", {}, &T::model_number, ItemUnit::Count, false, Group::Identity},
    InspectItem{
        "Firmware Version", {}, &T::firmware_version, ItemUnit::Count, false, Group::Identity},
    InspectItem{"ID", {}, &T::id, ItemUnit::Count, false, Group::Identity},
    InspectItem{"Baud Rate", {}, &T::baud_rate, ItemUnit::BaudRate, false, Group::Identity},
    InspectItem{"Return Delay Time",
                {},
                &T::return_delay_time,
                ItemUnit::ReturnDelay,
                false,
                Group::Identity},
    InspectItem{"Drive Mode", {}, &T::drive_mode, ItemUnit::Count, false, Group::Identity},
    InspectItem{"Operating Mode", {}, &T::operating_mode, ItemUnit::Count, false, Group::Identity},
    InspectItem{
        "Temperature Limit", {}, &T::temperature_limit, ItemUnit::Celsius, false, Group::Limits},
    InspectItem{
        "Max Voltage Limit", {}, &T::max_voltage_limit, ItemUnit::Volt, false, Group::Limits},
    InspectItem{
        "Min Voltage Limit", {}, &T::min_voltage_limit, ItemUnit::Volt, false, Group::Limits},
    InspectItem{"PWM Limit", {}, &T::pwm_limit, ItemUnit::PwmPercent, false, Group::Limits},
    InspectItem{
        "Current Limit", {}, &T::current_limit, ItemUnit::CurrentOrLoad, false, Group::Limits},
    InspectItem{"Velocity Limit", {}, &T::velocity_limit, ItemUnit::Velocity, false, Group::Limits},
    InspectItem{
        "Max Position Limit", {}, &T::max_position_limit, ItemUnit::Position, false, Group::Limits},
    InspectItem{
        "Min Position Limit", {}, &T::min_position_limit, ItemUnit::Position, false, Group::Limits},
    InspectItem{"Torque Enable", {}, &T::torque_enable, ItemUnit::Count, false, Group::State},
    InspectItem{"LED", {}, &T::led, ItemUnit::Count, false, Group::State},
    InspectItem{
        "Status Return Level", {}, &T::status_return_level, ItemUnit::Count, false, Group::State},
    InspectItem{"Hardware Error Status",
                {},
                &T::hardware_error_status,
                ItemUnit::Count,
                false,
                Group::State},
    InspectItem{"Shutdown", {}, &T::shutdown, ItemUnit::Count, false, Group::State},
    InspectItem{"Bus Watchdog", {}, &T::bus_watchdog, ItemUnit::BusWatchdog, false, Group::State},
    InspectItem{"Profile Acceleration",
                {},
                &T::profile_acceleration,
                ItemUnit::Acceleration,
                false,
                Group::State},
    InspectItem{
        "Profile Velocity", {}, &T::profile_velocity, ItemUnit::Velocity, false, Group::State},
    InspectItem{"Goal Position", {}, &T::goal_position, ItemUnit::Position, true, Group::State},
    InspectItem{"Present PWM", {}, &T::present_pwm, ItemUnit::PwmPercent, true, Group::State},
    InspectItem{"Present Current", "Present Load", &T::present_current, ItemUnit::CurrentOrLoad,
                true, Group::State},
    InspectItem{
        "Present Velocity", {}, &T::present_velocity, ItemUnit::Velocity, true, Group::State},
    InspectItem{
        "Present Position", {}, &T::present_position, ItemUnit::Position, true, Group::State},
    InspectItem{"Present Input Voltage",
                {},
                &T::present_input_voltage,
                ItemUnit::Volt,
                false,
                Group::State},
    InspectItem{
        "Present Temperature", {}, &T::present_temperature, ItemUnit::Celsius, false, Group::State},
};

/// Bits per second of Baud Rate values 0..7 (the e-manual's table); other values read as 0.
constexpr std::array<double, 8> kBaudBps{9600,    57600,   115200,  1000000,
                                         2000000, 3000000, 4000000, 4500000};
constexpr std::int64_t kWatchdogTripped = 255;

}  // namespace

std::span<const InspectItem> inspect_items() {
  return kInspectItems;
}

double inspect_value(const ServoModelInfo& m, const InspectItem& item, std::int64_t raw) {
  const ServoUnits& u = m.units;
  const auto value = static_cast<double>(raw);
  switch (item.unit) {
    case ItemUnit::Count:
      return value;
    case ItemUnit::BaudRate:
      return raw >= 0 && raw < static_cast<std::int64_t>(kBaudBps.size())
                 ? kBaudBps[static_cast<std::size_t>(raw)]
                 : 0.0;
    case ItemUnit::ReturnDelay:
      return value * u.return_delay_s_per_unit * 1e6;
    case ItemUnit::Celsius:
      return value * u.temperature_c_per_unit;
    case ItemUnit::Volt:
      return value * u.voltage_v_per_unit;
    case ItemUnit::PwmPercent:
      return value * u.pwm_percent_per_unit;
    case ItemUnit::CurrentOrLoad:
      return m.has_current_sensor ? value * u.current_ma_per_unit : value * u.load_percent_per_unit;
    case ItemUnit::Velocity:
      return value * u.deg_s_per_velocity_unit();
    case ItemUnit::Acceleration:
      return value * u.deg_s2_per_accel_unit();
    case ItemUnit::Position:
      return m.ticks_to_deg(static_cast<std::int32_t>(raw));
    case ItemUnit::BusWatchdog:
      return raw == kWatchdogTripped ? -1.0 : value * u.bus_watchdog_s_per_unit * 1e3;
  }
  return value;
}

std::string_view inspect_unit(const ServoModelInfo& m, const InspectItem& item) {
  switch (item.unit) {
    case ItemUnit::Count:
      return "";
    case ItemUnit::BaudRate:
      return "bps";
    case ItemUnit::ReturnDelay:
      return "us";
    case ItemUnit::Celsius:
      return "C";
    case ItemUnit::Volt:
      return "V";
    case ItemUnit::PwmPercent:
      return "%";
    case ItemUnit::CurrentOrLoad:
      return m.has_current_sensor ? "mA" : "%";
    case ItemUnit::Velocity:
      return "deg/s";
    case ItemUnit::Acceleration:
      return "deg/s^2";
    case ItemUnit::Position:
      return "deg";
    case ItemUnit::BusWatchdog:
      return "ms";
  }
  return "";
}

std::string_view inspect_name(const ServoModelInfo& m, const InspectItem& item) {
  if (!m.has_current_sensor && !item.name_without_current_sensor.empty()) {
    return item.name_without_current_sensor;
  }
  return item.name;
}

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
