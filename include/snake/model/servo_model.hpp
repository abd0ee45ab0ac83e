#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

/// The one table of servo-model facts (Dynamixel e-manual, 12 V figures): control-table
/// addresses, units, factory values, physical ranges and features, one entry per model. The bus,
/// the simulated servos, the emulator and the profile loader all read it; nothing else writes a
/// servo's address or unit down.
namespace snake {

/// One control-table item: where it is and how many bytes it takes. Size 0: the model has no
/// such item (an XL430 has no Current Limit).
struct ControlItem {
  std::uint16_t address = 0;
  std::uint16_t size = 0;

  constexpr bool present() const { return size != 0; }
  constexpr bool operator==(const ControlItem&) const = default;
};

/// The control-table items the console and the simulator use. The defaults are the X-series
/// (X430/X540, Protocol 2.0) layout; EEPROM items sit below ram_start and are writable only with
/// torque off.
struct ControlTable {
  ControlItem model_number{0, 2};
  ControlItem model_information{2, 4};
  ControlItem firmware_version{6, 1};
  ControlItem id{7, 1};
  ControlItem baud_rate{8, 1};
  ControlItem return_delay_time{9, 1};  ///< 2 us units
  ControlItem drive_mode{10, 1};
  ControlItem operating_mode{11, 1};
  ControlItem secondary_id{12, 1};
  ControlItem protocol_type{13, 1};
  ControlItem homing_offset{20, 4};
  ControlItem moving_threshold{24, 4};
  ControlItem temperature_limit{31, 1};
  ControlItem max_voltage_limit{32, 2};
  ControlItem min_voltage_limit{34, 2};
  ControlItem pwm_limit{36, 2};
  ControlItem current_limit{38, 2};  ///< only with a current sensor
  ControlItem velocity_limit{44, 4};
  ControlItem max_position_limit{48, 4};
  ControlItem min_position_limit{52, 4};
  ControlItem shutdown{63, 1};
  ControlItem torque_enable{64, 1};
  ControlItem led{65, 1};
  ControlItem status_return_level{68, 1};
  ControlItem registered_instruction{69, 1};
  ControlItem hardware_error_status{70, 1};
  ControlItem velocity_i_gain{76, 2};
  ControlItem velocity_p_gain{78, 2};
  ControlItem position_d_gain{80, 2};
  ControlItem position_i_gain{82, 2};
  ControlItem position_p_gain{84, 2};
  ControlItem feedforward_2nd_gain{88, 2};
  ControlItem feedforward_1st_gain{90, 2};
  ControlItem bus_watchdog{98, 1};  ///< 20 ms units; 255 (-1) after it tripped
  ControlItem goal_pwm{100, 2};
  ControlItem goal_current{102, 2};  ///< only with a current sensor
  ControlItem goal_velocity{104, 4};
  ControlItem profile_acceleration{108, 4};
  ControlItem profile_velocity{112, 4};
  ControlItem goal_position{116, 4};
  ControlItem realtime_tick{120, 2};
  ControlItem moving{122, 1};
  ControlItem moving_status{123, 1};
  ControlItem present_pwm{124, 2};
  /// Present Current (signed, current units) with a current sensor, Present Load (signed, load
  /// units) without: the same address, different meaning (see ServoModelInfo::load_sensing).
  ControlItem present_current{126, 2};
  ControlItem present_velocity{128, 4};
  ControlItem present_position{132, 4};
  ControlItem velocity_trajectory{136, 4};
  ControlItem position_trajectory{140, 4};
  ControlItem present_input_voltage{144, 2};
  ControlItem present_temperature{146, 1};
  ControlItem backup_ready{147, 1};
  ControlItem indirect_address_1{168, 2};  ///< Indirect Address 1..indirect_count, 2 bytes each
  ControlItem indirect_data_1{224, 1};     ///< Indirect Data 1..indirect_count, 1 byte each

  std::uint16_t ram_start = 64;
  /// Indirect Address/Data pairs in the first block (168.., 224..). The firmware has a second
  /// block (578.., 634..) that the console does not use.
  std::uint16_t indirect_count = 28;
  /// The first address past Indirect Data `indirect_count` (the part of the table used here).
  constexpr std::uint16_t end() const {
    return static_cast<std::uint16_t>(indirect_data_1.address + indirect_count);
  }
};

/// The X-series layout, for code that needs the addresses as constants (switch labels).
inline constexpr ControlTable kXSeriesControlTable{};

/// The Protocol 1.0 layout (AX-12A, AX-18A, MX series in 1.0), in the same struct: an item keeps
/// its meaning, only its place and size change. Items Protocol 1.0 lacks have size 0 (Operating
/// Mode, Hardware Error Status, Bus Watchdog, indirect addressing). Renamed items:
/// min/max_position_limit are the CW/CCW Angle Limits (6, 8; both 0 is wheel mode),
/// profile_velocity is Moving Speed (32), present_current is Present Load (40) and
/// present_velocity Present Speed (38), both sign-magnitude (bit 10 the direction, see
/// dxl1::decode_signed10). end() is the first address past the AX table (50).
constexpr ControlTable protocol1_control_table() {
  ControlTable t;
  constexpr ControlItem none{0, 0};
  t.model_number = {0, 2};
  t.model_information = none;
  t.firmware_version = {2, 1};
  t.id = {3, 1};
  t.baud_rate = {4, 1};          ///< bps = 2000000 / (value + 1): 1 = 1 Mbps
  t.return_delay_time = {5, 1};  ///< 2 us units, factory 250
  t.drive_mode = none;
  t.operating_mode = none;
  t.secondary_id = none;
  t.protocol_type = none;
  t.homing_offset = none;
  t.moving_threshold = none;
  t.min_position_limit = {6, 2};  ///< CW Angle Limit
  t.max_position_limit = {8, 2};  ///< CCW Angle Limit
  t.temperature_limit = {11, 1};
  t.min_voltage_limit = {12, 1};  ///< 0.1 V, one byte
  t.max_voltage_limit = {13, 1};
  t.pwm_limit = none;
  t.current_limit = none;
  t.velocity_limit = none;
  t.status_return_level = {16, 1};
  t.shutdown = {18, 1};  ///< Alarm Shutdown: error bits that cut torque (factory 0x24)
  t.torque_enable = {24, 1};
  t.led = {25, 1};
  t.goal_position = {30, 2};
  t.profile_velocity = {32, 2};  ///< Moving Speed; 0 = the motor's maximum
  t.present_position = {36, 2};
  t.present_velocity = {38, 2};  ///< Present Speed, sign-magnitude
  t.present_current = {40, 2};   ///< Present Load, sign-magnitude, 0.1 %
  t.present_input_voltage = {42, 1};
  t.present_temperature = {43, 1};
  t.registered_instruction = {44, 1};
  t.moving = {46, 1};
  t.hardware_error_status = none;
  t.velocity_i_gain = none;
  t.velocity_p_gain = none;
  t.position_d_gain = none;
  t.position_i_gain = none;
  t.position_p_gain = none;
  t.feedforward_2nd_gain = none;
  t.feedforward_1st_gain = none;
  t.bus_watchdog = none;
  t.goal_pwm = none;
  t.goal_current = none;
  t.goal_velocity = none;
  t.profile_acceleration = none;
  t.realtime_tick = none;
  t.moving_status = none;
  t.present_pwm = none;
  t.velocity_trajectory = none;
  t.position_trajectory = none;
  t.backup_ready = none;
  t.indirect_address_1 = {50, 0};
  t.indirect_data_1 = {50, 0};
  t.indirect_count = 0;
  t.ram_start = 24;
  return t;
}
inline constexpr ControlTable kProtocol1ControlTable = protocol1_control_table();

/// What address 126 reports.
enum class LoadSensing {
  CurrentMilliamps,  ///< Present Current, `current_ma_per_unit` mA per unit
  LoadPercent,       ///< Present Load, `load_percent_per_unit` % of the maximum torque per unit
};

/// The units of the control table's items.
struct ServoUnits {
  double ticks_per_rev = 4096.0;
  std::int32_t centre_tick = 2048;           ///< a servo angle of 0 deg
  double velocity_rpm_per_unit = 0.229;      ///< velocities and Profile Velocity
  double accel_rev_min2_per_unit = 214.577;  ///< Profile Acceleration
  double current_ma_per_unit = 2.69;         ///< current items; 0 without a current sensor
  double load_percent_per_unit = 0.1;        ///< Present Load, without a current sensor
  double voltage_v_per_unit = 0.1;
  double temperature_c_per_unit = 1.0;
  double bus_watchdog_s_per_unit = 0.020;
  double return_delay_s_per_unit = 2e-6;
  double pwm_percent_per_unit = 0.113;

  constexpr double deg_per_tick() const { return 360.0 / ticks_per_rev; }
  constexpr double deg_s_per_velocity_unit() const { return velocity_rpm_per_unit * 6.0; }
  constexpr double deg_s2_per_accel_unit() const {
    return accel_rev_min2_per_unit * 360.0 / 3600.0;
  }
};

/// What the servo can physically hold or report, in table units: a reading outside these is
/// impossible (a corrupted reply, a wrong model), not a measurement.
struct ServoRanges {
  /// Present Position and Goal Position in Position Mode (3): one turn.
  std::int32_t position_min_ticks = 0;
  std::int32_t position_max_ticks = 4095;
  /// Goal Position range in Extended Position Mode (4, 5): +-256 turns.
  std::int32_t extended_position_ticks = 1048575;
  std::uint32_t velocity_limit_max = 1023;  ///< Velocity Limit range top, velocity units
  /// The largest |Present Current| (current units; = the Current Limit range top) or
  /// |Present Load| (load units: 100.0 %).
  std::int32_t present_current_abs_max = 0;
  std::uint16_t voltage_limit_min = 0;  ///< range of both voltage limits, 0.1 V
  std::uint16_t voltage_limit_max = 0;
  std::uint8_t temperature_limit_max = 100;
  std::uint8_t bus_watchdog_max = 127;  ///< 20 ms units; 0 off
  std::uint16_t pwm_limit_max = 885;
  std::uint32_t profile_max = 32767;  ///< Profile Velocity and Acceleration range top
  std::uint8_t return_delay_max = 254;
};

/// The values a new servo comes with (factory reset).
struct ServoFactory {
  std::uint8_t id = 1;
  std::uint8_t baud_rate_code = 1;  ///< 57600 bps
  std::uint8_t return_delay_2us = 250;
  std::uint8_t operating_mode = 3;
  std::uint8_t temperature_limit_c = 80;
  std::uint16_t max_voltage_limit = 0;  ///< 0.1 V
  std::uint16_t min_voltage_limit = 0;
  std::uint16_t current_limit = 0;  ///< current units; 0 without a sensor
  std::uint32_t velocity_limit = 0;
  std::uint8_t shutdown = 0x34;  ///< overload, electrical shock, overheating
  std::uint16_t velocity_i_gain = 0;
  std::uint16_t velocity_p_gain = 0;
  std::uint16_t position_p_gain = 0;
};

/// What the firmware offers.
struct ServoFeatures {
  /// FAST_SYNC_READ and FAST_BULK_READ from this firmware version on; 0: never.
  std::uint8_t fast_read_min_firmware = 45;
  bool indirect_addressing = true;
  bool bus_watchdog = true;
  /// Bit n set: Operating Mode n is accepted.
  std::uint32_t operating_modes = 0;
};

/// The motor at 12 V (e-manual specifications), for the simulator and the console's limits.
struct ServoMotor {
  double no_load_rpm = 0.0;
  double stall_current_ma = 0.0;
  double stall_torque_nm = 0.0;
  /// How long the servo ignores the bus after REBOOT or FACTORY_RESET. Not in the datasheet:
  /// about 0.4 s measured on X-series servos (reported in ROBOTIS-GIT/emanual#1698).
  double boot_time_s = 0.4;
};

constexpr std::uint32_t operating_mode_bit(int mode) {
  return std::uint32_t{1} << mode;
}

/// Everything the console knows about one servo model.
struct ServoModelInfo {
  std::string_view name;           ///< as written in robot profiles, e.g. "xm430-w350"
  std::uint16_t model_number = 0;  ///< what PING reports
  ControlTable items;
  ServoUnits units;
  ServoRanges ranges;
  ServoFactory factory;
  ServoFeatures features;
  ServoMotor motor;
  /// The Dynamixel protocol the model speaks on the console's bus: 2.0 (X-series) or 1.0 (AX,
  /// MX in 1.0). A robot profile's `[bus] protocol` must match its servo model's.
  double protocol_version = 2.0;

  // ---- Derived facts (the profile loader's view) ---------------------------------------------

  /// Factory Temperature Limit (address 31), deg C.
  double firmware_temperature_limit_c = 0.0;
  bool has_current_sensor = false;
  /// Factory Current Limit in mA; 0 when there is no current sensor.
  double max_current_ma = 0.0;
  double no_load_speed_deg_s = 0.0;  ///< at 12 V

  LoadSensing load_sensing() const {
    return has_current_sensor ? LoadSensing::CurrentMilliamps : LoadSensing::LoadPercent;
  }
  /// Whether FAST_SYNC_READ works with this firmware.
  bool supports_fast_read(std::uint8_t firmware) const {
    return features.fast_read_min_firmware != 0 && firmware >= features.fast_read_min_firmware;
  }

  // ---- Conversions (total: defined for every input) ------------------------------------------

  /// Servo angle (degrees) of a position in ticks; exact for every int32 (no overflow).
  double ticks_to_deg(std::int32_t ticks) const {
    return (static_cast<double>(ticks) - static_cast<double>(units.centre_tick)) *
           units.deg_per_tick();
  }
  /// Goal Position for a servo angle, clamped to the one-turn range; nothing for a non-finite
  /// angle (refused: there is no position to clamp NaN to).
  std::optional<std::uint32_t> checked_goal_ticks(double servo_deg) const {
    if (!std::isfinite(servo_deg)) return std::nullopt;
    const double lo = ranges.position_min_ticks;
    const double hi = ranges.position_max_ticks;
    // A finite double divides and rounds without trouble; only the clamped value is cast.
    const double ticks = std::round(servo_deg / units.deg_per_tick()) + units.centre_tick;
    return static_cast<std::uint32_t>(ticks < lo ? lo : (ticks > hi ? hi : ticks));
  }
  /// Present Current in mA; nothing without a current sensor (address 126 is then a load).
  std::optional<double> current_ma(std::int16_t units_read) const {
    if (!has_current_sensor) return std::nullopt;
    return units_read * units.current_ma_per_unit;
  }
  /// Present Load in % of the maximum torque; nothing with a current sensor.
  std::optional<double> load_percent(std::int16_t units_read) const {
    if (has_current_sensor) return std::nullopt;
    return units_read * units.load_percent_per_unit;
  }
  double velocity_deg_s(std::int32_t units_read) const {
    return units_read * units.deg_s_per_velocity_unit();
  }
  double voltage_v(std::uint16_t units_read) const { return units_read * units.voltage_v_per_unit; }

  // ---- Plausibility: readings the servo cannot physically produce ---------------------------

  /// Present Position in Position Mode (3): one turn, 0..4095.
  bool plausible_position(std::int32_t ticks) const {
    return ticks >= ranges.position_min_ticks && ticks <= ranges.position_max_ticks;
  }
  bool plausible_current(std::int16_t units_read) const {
    return units_read >= -ranges.present_current_abs_max &&
           units_read <= ranges.present_current_abs_max;
  }
  bool plausible_velocity(std::int32_t units_read) const {
    const auto max = static_cast<std::int64_t>(ranges.velocity_limit_max);
    return units_read >= -max && units_read <= max;
  }
  /// Input voltage: within what the voltage limits can be set to, with a margin of a quarter
  /// (a sagging or spiking supply is real; 0 V or 25 V on a 12 V servo is not a reading).
  bool plausible_voltage(std::uint16_t units_read) const {
    return units_read * 4 >= ranges.voltage_limit_min * 3 &&
           units_read * 4 <= ranges.voltage_limit_max * 5;
  }
  /// Present Temperature: the firmware cuts torque at its limit (at most 100 C); a reading far
  /// past that (or below freezing) is corrupt.
  bool plausible_temperature(std::uint8_t c) const { return c <= 150; }
};

// ---- The detail view's items (servo.inspect) -------------------------------------------------

/// The program's unit a control-table item is shown in, and so how its raw value converts.
enum class ItemUnit : std::uint8_t {
  Count,          ///< as read: a number, a mode, a flag, a bit field ("")
  BaudRate,       ///< Baud Rate's code, shown as bits per second ("bps")
  ReturnDelay,    ///< 2 us units, shown in microseconds ("us")
  Celsius,        ///< "C"
  Volt,           ///< 0.1 V units ("V")
  PwmPercent,     ///< 0.113 % units ("%")
  CurrentOrLoad,  ///< current units in mA ("mA"); Present Load in % on models without a sensor
  Velocity,       ///< 0.229 rpm units, shown in deg/s ("deg/s")
  Acceleration,   ///< 214.577 rev/min^2 units, shown in deg/s^2 ("deg/s^2")
  Position,       ///< ticks, shown as the servo's angle from its centre tick ("deg")
  BusWatchdog,    ///< 20 ms units ("ms"); the firmware's 255 (tripped) shows as -1
};

/// One item of the detail view: its e-manual name, where it is, how it converts.
struct InspectItem {
  std::string_view name;
  /// Its name on models without a current sensor (Present Current is Present Load there), or
  /// empty for the same name.
  std::string_view name_without_current_sensor;
  ControlItem ControlTable::*item = nullptr;
  ItemUnit unit = ItemUnit::Count;
  bool is_signed = false;
  enum class Group : std::uint8_t { Identity, Limits, State } group = Group::Identity;
};

/// The control-table items servo.inspect reads and the detail view lists, in order: identity
/// (model, firmware, id, baud, return delay, drive and operating mode), limits (temperature,
/// voltages, PWM, current, velocity, positions), state (torque, LED, status return level,
/// hardware error, present values, Bus Watchdog, Shutdown). An item a model lacks (size 0 in
/// its table, such as an XL430's Current Limit) is left out for that model.
std::span<const InspectItem> inspect_items();

/// `raw` (the item's bytes as read, sign-extended when the item is signed) in the program's
/// units on `model`.
double inspect_value(const ServoModelInfo& model, const InspectItem& item, std::int64_t raw);
/// The unit text for `item` on `model`: "C", "V", "%", "mA", "deg/s", "deg/s^2", "deg", "us",
/// "ms", "bps" or "" (static storage).
std::string_view inspect_unit(const ServoModelInfo& model, const InspectItem& item);
/// The item's name on `model` (static storage).
std::string_view inspect_name(const ServoModelInfo& model, const InspectItem& item);

/// Every servo model the console knows.
std::span<const ServoModelInfo> servo_models();
/// As a vector, for callers that predate servo_models().
const std::vector<ServoModelInfo>& known_servo_models();
/// The model with that robot-profile name, or nothing.
std::optional<ServoModelInfo> find_servo_model(std::string_view name);
/// The same without a copy: a pointer into the table, or nullptr.
const ServoModelInfo* servo_model_named(std::string_view name);
/// The model whose PING reports `model_number`, or nullptr.
const ServoModelInfo* servo_model_numbered(std::uint16_t model_number);
/// The model that robot profiles get when they name none: the XM430-W350.
const ServoModelInfo& default_servo_model();

}  // namespace snake
