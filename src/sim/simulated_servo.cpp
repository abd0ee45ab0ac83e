#include "snake/sim/simulated_servo.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

#include "snake/bus/protocol.hpp"

namespace snake::sim {

namespace detail {

enum class Access : std::uint8_t { Reserved, ReadOnly, Eeprom, Ram };

/// One control-table item of a model: where, how wide, who may write it, its range and its
/// factory value.
struct Item {
  std::uint16_t address = 0;
  std::uint16_t size = 1;
  Access access = Access::Ram;
  bool is_signed = false;
  std::int64_t min = 0;
  std::int64_t max = 0;
  std::int64_t initial = 0;
};

/// Datasheet facts about one model (e-manual, 12 V).
struct ModelSpec {
  ServoModel model;
  std::string_view name;
  std::uint16_t number;
  std::uint8_t temperature_limit_c;
  std::uint16_t max_voltage;  // 0.1 V, also the top of both voltage limits' range
  std::uint16_t min_voltage;  // 0.1 V, also the bottom of that range
  bool current_sensor;
  std::uint16_t current_limit;   // 2.69 mA units; 0 without a sensor
  std::uint32_t velocity_limit;  // 0.229 rpm units
  double no_load_rpm;
  double stall_current_ma;
  std::uint16_t velocity_i_gain;
  std::uint16_t velocity_p_gain;
  std::uint16_t position_p_gain;
  std::uint32_t operating_modes;  // bit n set: Operating Mode n is accepted
};

struct ModelLayout {
  const ModelSpec* spec = nullptr;
  std::vector<Item> items;
  std::array<std::int16_t, kControlTableSize> item_at{};  // index into items, or -1
};

}  // namespace detail

namespace {

using detail::Access;
using detail::Item;
using detail::ModelLayout;
using detail::ModelSpec;
using dxl2::StatusError;
namespace xs = dxl2::xseries;

constexpr std::uint32_t mode_bit(int mode) {
  return std::uint32_t{1} << mode;
}

constexpr std::array<ModelSpec, 2> kModels{{
    {ServoModel::Xm430W350, "xm430-w350", 1020, 80, 160, 95, true, 1193, 200, 46.0, 2300.0, 1920,
     100, 800, mode_bit(0) | mode_bit(1) | mode_bit(3) | mode_bit(4) | mode_bit(5) | mode_bit(16)},
    {ServoModel::Xl430W250, "xl430-w250", 1060, 72, 140, 60, false, 0, 265, 57.0, 1400.0, 1000, 100,
     640, mode_bit(1) | mode_bit(3) | mode_bit(4) | mode_bit(16)},
}};

// Units of the control table.
constexpr double kTicksPerRev = 4096.0;
constexpr double kVelocityUnitTicksS = 0.229 * kTicksPerRev / 60.0;    // 0.229 rpm
constexpr double kAccelUnitTicksS2 = 214.577 * kTicksPerRev / 3600.0;  // 214.577 rev/min^2
constexpr double kCurrentUnitMa = 2.69;
constexpr double kWatchdogUnitS = 0.020;
constexpr double kReturnDelayUnitS = 2e-6;

// The model's constants (see the class comment).
constexpr double kMaxStepS = 0.001;   // internal step while anything moves
constexpr double kRestStepS = 0.010;  // at rest only the slow thermal state changes
constexpr double kFollowingLagS = 0.015;
constexpr double kMotorAccelTicksS2 = 40000.0;
constexpr double kAccelMaPerTickS2 = 0.0044;  // ~0.05 mA per deg/s^2
constexpr double kErrorMaPerTick = 4.0;       // ~45 mA per degree of following error
constexpr double kNoiseMa = 4.0;
constexpr double kHeatCPerA2S = 0.1;
constexpr double kCoolingTauS = 300.0;
constexpr double kForcedHeatCPerS = 25.0;
constexpr double kForcedOvershootC = 2.0;
constexpr double kOverloadS = 1.0;
constexpr double kInPositionTicks = 20.0;
constexpr std::int64_t kExtendedRangeTicks = 1048575;  // +-256 turns

constexpr std::uint16_t kRegisteredInstruction = 69;
constexpr std::uint16_t kMovingThreshold = 24;
constexpr std::uint16_t kPwmLimit = 36;
constexpr std::uint16_t kGoalPwm = 100;
constexpr std::uint16_t kGoalCurrent = 102;
constexpr std::uint16_t kGoalVelocity = 104;
constexpr std::uint16_t kRealtimeTick = 120;
constexpr std::uint16_t kPresentPwm = 124;
constexpr std::uint16_t kVelocityTrajectory = 136;
constexpr std::uint16_t kPositionTrajectory = 140;
constexpr std::uint16_t kIndirectCount = 28;
constexpr std::uint8_t kWatchdogTripped = 0xFF;
constexpr std::int64_t kI32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kI32Max = std::numeric_limits<std::int32_t>::max();

std::size_t model_index(ServoModel model) {
  return model == ServoModel::Xl430W250 ? 1 : 0;
}

ModelLayout make_layout(const ModelSpec& m) {
  constexpr Access RO = Access::ReadOnly;
  constexpr Access E = Access::Eeprom;
  constexpr Access R = Access::Ram;
  ModelLayout layout;
  layout.spec = &m;
  std::vector<Item>& v = layout.items;
  v = {
      {0, 2, RO, false, 0, 0xFFFF, m.number},
      {2, 4, RO, false, 0, 0, 0},  // Model Information
      {6, 1, RO, false, 0, 255, 0},
      {7, 1, E, false, 0, dxl2::kMaxServoId, 1},
      {8, 1, E, false, 0, 7, 1},
      {9, 1, E, false, 0, 254, 250},
      {10, 1, E, false, 0, 13, 0},             // Drive Mode: bits 0, 2 and 3
      {11, 1, E, false, 0, 16, 3},             // also checked against the model's modes
      {12, 1, E, false, 0, 255, 255},          // Secondary ID
      {13, 1, E, false, 1, 2, 2},              // Protocol Type (stored only)
      {20, 4, E, true, -1044479, 1044479, 0},  // Homing Offset (stored only)
      {kMovingThreshold, 4, E, false, 0, 1023, 10},
      {31, 1, E, false, 0, 100, m.temperature_limit_c},
      {32, 2, E, false, m.min_voltage, m.max_voltage, m.max_voltage},
      {34, 2, E, false, m.min_voltage, m.max_voltage, m.min_voltage},
      {kPwmLimit, 2, E, false, 0, 885, 885},
  };
  if (m.current_sensor) v.push_back({38, 2, E, false, 0, m.current_limit, m.current_limit});
  const std::vector<Item> rest = {
      {44, 4, E, false, 0, 1023, m.velocity_limit},
      {48, 4, E, false, 0, 4095, 4095},
      {52, 4, E, false, 0, 4095, 0},
      {63, 1, E, false, 0, 255, 0x34},
      {64, 1, R, false, 0, 1, 0},
      {65, 1, R, false, 0, 1, 0},
      {68, 1, R, false, 0, 2, 2},
      {kRegisteredInstruction, 1, RO, false, 0, 1, 0},
      {70, 1, RO, false, 0, 255, 0},
      {76, 2, R, false, 0, 16383, m.velocity_i_gain},
      {78, 2, R, false, 0, 16383, m.velocity_p_gain},
      {80, 2, R, false, 0, 16383, 0},
      {82, 2, R, false, 0, 16383, 0},
      {84, 2, R, false, 0, 16383, m.position_p_gain},
      {88, 2, R, false, 0, 16383, 0},
      {90, 2, R, false, 0, 16383, 0},
      {98, 1, R, false, 0, 127, 0},
      {kGoalPwm, 2, R, true, -885, 885, 885},
  };
  v.insert(v.end(), rest.begin(), rest.end());
  if (m.current_sensor) {
    v.push_back({kGoalCurrent, 2, R, true, -m.current_limit, m.current_limit, m.current_limit});
  }
  const std::vector<Item> present = {
      {kGoalVelocity, 4, R, true, -1023, 1023, 0},
      {108, 4, R, false, 0, 32767, 0},
      {112, 4, R, false, 0, 32767, 0},
      {116, 4, R, true, -kExtendedRangeTicks, kExtendedRangeTicks, 0},
      {kRealtimeTick, 2, RO, false, 0, 0, 0},
      {122, 1, RO, false, 0, 0, 0},
      {123, 1, RO, false, 0, 0, 0},
      {kPresentPwm, 2, RO, true, 0, 0, 0},
      {126, 2, RO, true, 0, 0, 0},
      {128, 4, RO, true, 0, 0, 0},
      {132, 4, RO, true, 0, 0, 0},
      {kVelocityTrajectory, 4, RO, true, 0, 0, 0},
      {kPositionTrajectory, 4, RO, true, 0, 0, 0},
      {144, 2, RO, false, 0, 0, 0},
      {146, 1, RO, false, 0, 0, 0},
      {147, 1, RO, false, 0, 0, 0},  // Backup Ready
  };
  v.insert(v.end(), present.begin(), present.end());
  for (std::uint16_t n = 0; n < kIndirectCount; ++n) {
    // Factory: Indirect Address n points at Indirect Data n, so the data bytes are plain storage.
    v.push_back({static_cast<std::uint16_t>(xs::kIndirectAddress1.address + 2 * n), 2, R, false,
                 xs::kRamStart, static_cast<std::int64_t>(kControlTableSize - 1),
                 xs::kIndirectData1.address + n});
  }
  for (std::uint16_t n = 0; n < kIndirectCount; ++n) {
    v.push_back(
        {static_cast<std::uint16_t>(xs::kIndirectData1.address + n), 1, R, false, 0, 255, 0});
  }
  layout.item_at.fill(-1);
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (std::uint16_t b = 0; b < v[i].size; ++b) {
      layout.item_at[v[i].address + b] = static_cast<std::int16_t>(i);
    }
  }
  return layout;
}

const ModelLayout& layout_for(ServoModel model) {
  static const std::array<ModelLayout, 2> layouts{make_layout(kModels[0]), make_layout(kModels[1])};
  return layouts[model_index(model)];
}

std::int64_t get(std::span<const std::uint8_t> table, std::uint16_t address, std::uint16_t size,
                 bool is_signed) {
  std::uint64_t raw = 0;
  for (std::uint16_t b = 0; b < size; ++b) {
    raw |= static_cast<std::uint64_t>(table[address + b]) << (8 * b);
  }
  if (is_signed && size < 8) {
    const std::uint64_t sign = std::uint64_t{1} << (8 * size - 1);
    if ((raw & sign) != 0) raw |= ~((sign << 1) - 1);
  }
  return static_cast<std::int64_t>(raw);
}

void put(std::span<std::uint8_t> table, std::uint16_t address, std::uint16_t size,
         std::int64_t value) {
  const auto raw = static_cast<std::uint64_t>(value);
  for (std::uint16_t b = 0; b < size; ++b) {
    table[address + b] = static_cast<std::uint8_t>((raw >> (8 * b)) & 0xFF);
  }
}

std::int64_t round_to(double value, std::int64_t lo, std::int64_t hi) {
  return std::clamp(static_cast<std::int64_t>(std::llround(value)), lo, hi);
}

std::uint8_t code(StatusError error) {
  return static_cast<std::uint8_t>(error);
}

bool is_indirect_data(std::uint16_t address) {
  return address >= xs::kIndirectData1.address &&
         address < xs::kIndirectData1.address + kIndirectCount;
}

}  // namespace

// ---- Free functions ------------------------------------------------------------------------

std::string_view servo_model_name(ServoModel model) {
  return kModels[model_index(model)].name;
}

std::optional<ServoModel> find_servo_model(std::string_view name) {
  for (const ModelSpec& m : kModels) {
    if (m.name == name) return m.model;
  }
  return std::nullopt;
}

std::uint16_t servo_model_number(ServoModel model) {
  return kModels[model_index(model)].number;
}

std::optional<int> baud_rate_bps(std::uint8_t code_value) {
  static constexpr std::array<int, 8> kBps{9600,    57600,   115200,  1000000,
                                           2000000, 3000000, 4000000, 4500000};
  if (code_value >= kBps.size()) return std::nullopt;
  return kBps[code_value];
}

std::optional<std::uint8_t> baud_rate_code(int bps) {
  for (std::uint8_t c = 0; c < 8; ++c) {
    if (baud_rate_bps(c) == bps) return c;
  }
  return std::nullopt;
}

// ---- SimulatedServo ------------------------------------------------------------------------

SimulatedServo::SimulatedServo(const SimulatedServoConfig& config, std::uint64_t noise_seed)
    : config_(config),
      layout_(&layout_for(config.model)),
      rng_(noise_seed),
      profile_ticks_(config.initial_position_ticks),
      position_ticks_(config.initial_position_ticks),
      temperature_c_(config.ambient_c),
      ambient_c_(config.ambient_c),
      load_ma_(config.load_ma),
      input_voltage_v_(config.input_voltage_v) {
  load_defaults(config.id, config.baud_rate_code.value_or(3), config.return_delay_2us, true);
  sync_table();
}

void SimulatedServo::load_defaults(std::uint8_t id, std::uint8_t baud_code,
                                   std::uint8_t return_delay_2us, bool eeprom_too) {
  for (const Item& item : layout_->items) {
    if (eeprom_too || item.address >= xs::kRamStart) {
      put(table_, item.address, item.size, item.initial);
    }
  }
  if (eeprom_too) {
    table_[xs::kFirmwareVersion.address] = config_.firmware_version;
    table_[xs::kId.address] = id;
    table_[xs::kBaudRate.address] = baud_code;
    table_[xs::kReturnDelayTime.address] = return_delay_2us;
  }
  put(table_, xs::kGoalPosition.address, 4, std::llround(position_ticks_));
}

std::uint16_t SimulatedServo::resolve(std::uint16_t address) const {
  if (!is_indirect_data(address)) return address;
  const auto n = static_cast<std::uint16_t>(address - xs::kIndirectData1.address);
  const std::uint16_t target = dxl2::decode_u16(table_, xs::kIndirectAddress1.address + 2u * n);
  return target >= xs::kRamStart && target < kControlTableSize ? target : address;
}

std::uint8_t SimulatedServo::with_flags(StatusError error) const {
  return static_cast<std::uint8_t>(code(error) | error_flags());
}

std::uint8_t SimulatedServo::error_flags() const {
  return hardware_error_status() != 0 ? dxl2::kAlertBit : 0;
}

std::uint8_t SimulatedServo::read(std::uint16_t address, std::uint16_t length,
                                  std::vector<std::uint8_t>& out) const {
  if (length == 0) return with_flags(StatusError::DataLength);
  if (address >= kControlTableSize) return with_flags(StatusError::DataRange);
  if (std::size_t{address} + length > kControlTableSize) {
    return with_flags(StatusError::DataLength);
  }
  for (std::uint16_t i = 0; i < length; ++i) {
    out.push_back(table_[resolve(static_cast<std::uint16_t>(address + i))]);
  }
  return error_flags();
}

StatusError SimulatedServo::check_value(std::uint16_t item_address, std::int64_t value,
                                        std::span<const std::uint8_t> table) const {
  const ModelSpec& spec = *layout_->spec;
  const auto limit = [&](std::uint16_t address, std::uint16_t size) {
    return get(table, address, size, false);
  };
  switch (item_address) {
    case xs::kOperatingMode.address:
      return value <= 31 && (spec.operating_modes & mode_bit(static_cast<int>(value))) != 0
                 ? StatusError::None
                 : StatusError::DataRange;
    case xs::kGoalPosition.address: {
      if (watchdog_tripped_) return StatusError::DataRange;
      if (table[xs::kOperatingMode.address] == 3) {
        const std::int64_t lo = limit(xs::kMinPositionLimit.address, 4);
        const std::int64_t hi = limit(xs::kMaxPositionLimit.address, 4);
        return value < lo || value > hi ? StatusError::DataLimit : StatusError::None;
      }
      break;
    }
    case kGoalVelocity:
      if (watchdog_tripped_) return StatusError::DataRange;
      return std::abs(value) > limit(xs::kVelocityLimit.address, 4) ? StatusError::DataLimit
                                                                    : StatusError::None;
    case kGoalCurrent:
      if (watchdog_tripped_) return StatusError::DataRange;
      return std::abs(value) > limit(xs::kCurrentLimit.address, 2) ? StatusError::DataLimit
                                                                   : StatusError::None;
    case kGoalPwm:
      if (watchdog_tripped_) return StatusError::DataRange;
      return std::abs(value) > limit(kPwmLimit, 2) ? StatusError::DataLimit : StatusError::None;
    case xs::kBusWatchdog.address:
      // Leaving the tripped state takes a 0 first, as on the firmware.
      if (watchdog_tripped_ && value != 0) return StatusError::DataRange;
      break;
    default:
      break;
  }
  const Item& item = layout_->items[static_cast<std::size_t>(layout_->item_at[item_address])];
  return value < item.min || value > item.max ? StatusError::DataRange : StatusError::None;
}

std::uint8_t SimulatedServo::write(std::uint16_t address, std::span<const std::uint8_t> data) {
  if (data.empty()) return with_flags(StatusError::DataLength);
  if (address >= kControlTableSize) return with_flags(StatusError::DataRange);
  const std::size_t end = address + data.size();
  if (end > kControlTableSize) return with_flags(StatusError::DataLength);

  // The firmware takes whole items only; Indirect Data items are one byte, so always whole.
  for (const std::size_t edge : {std::size_t{address}, end - 1}) {
    const std::int16_t index = layout_->item_at[edge];
    if (index < 0) continue;
    const Item& item = layout_->items[static_cast<std::size_t>(index)];
    if (item.address < address || item.address + item.size > end) {
      return with_flags(StatusError::DataLength);
    }
  }

  std::array<std::uint8_t, kControlTableSize> next = table_;
  std::array<bool, kControlTableSize> touched{};
  const bool torque = torque_enabled();
  for (std::size_t i = 0; i < data.size(); ++i) {
    const std::uint16_t target = resolve(static_cast<std::uint16_t>(address + i));
    const std::int16_t index = layout_->item_at[target];
    if (index < 0) continue;  // reserved: the firmware ignores it
    const Access access = layout_->items[static_cast<std::size_t>(index)].access;
    if (access == Access::ReadOnly) return with_flags(StatusError::Access);
    if (access == Access::Eeprom && torque) return with_flags(StatusError::Access);
    next[target] = data[i];
    touched[target] = true;
  }
  for (const Item& item : layout_->items) {
    bool any = false;
    for (std::uint16_t b = 0; b < item.size; ++b) any = any || touched[item.address + b];
    if (!any) continue;
    const StatusError error =
        check_value(item.address, get(next, item.address, item.size, item.is_signed), next);
    if (error != StatusError::None) return with_flags(error);
  }

  const std::uint8_t old_torque = table_[xs::kTorqueEnable.address];
  table_ = next;
  apply_side_effects(touched, old_torque);
  sync_table();
  return error_flags();
}

void SimulatedServo::apply_side_effects(const std::array<bool, kControlTableSize>& touched,
                                        std::uint8_t old_torque) {
  std::uint8_t& torque = table_[xs::kTorqueEnable.address];
  if (touched[xs::kTorqueEnable.address] && torque != old_torque) {
    if (torque != 0) {
      if ((hardware_error_status() & table_[xs::kShutdown.address]) != 0) {
        torque = 0;  // the firmware keeps torque off until REBOOT
      } else {
        stop_profile();  // the profile starts from where the shaft is
        last_traffic_s_ = time_s_;
      }
    } else {
      stop_profile();
    }
  }
  if (touched[xs::kBusWatchdog.address]) {
    if (table_[xs::kBusWatchdog.address] == 0) watchdog_tripped_ = false;
    last_traffic_s_ = time_s_;
  }
}

std::uint8_t SimulatedServo::reg_write(std::uint16_t address, std::span<const std::uint8_t> data) {
  if (data.empty()) return with_flags(StatusError::DataLength);
  if (address >= kControlTableSize) return with_flags(StatusError::DataRange);
  if (address + data.size() > kControlTableSize) return with_flags(StatusError::DataLength);
  std::vector<std::uint8_t> pending;
  dxl2::append_u16(address, pending);
  pending.insert(pending.end(), data.begin(), data.end());
  registered_ = std::move(pending);
  table_[kRegisteredInstruction] = 1;
  return error_flags();
}

void SimulatedServo::action() {
  if (!registered_) return;
  const std::vector<std::uint8_t> pending = std::move(*registered_);
  registered_.reset();
  table_[kRegisteredInstruction] = 0;
  // An error here has no status packet to go in: ACTION's reply is sent before it runs.
  static_cast<void>(
      write(dxl2::decode_u16(pending), std::span<const std::uint8_t>(pending).subspan(2)));
}

std::uint8_t SimulatedServo::factory_reset(std::uint8_t option) {
  if (option != 0xFF && option != 0x01 && option != 0x02) {
    return with_flags(StatusError::DataRange);
  }
  if (torque_enabled()) return with_flags(StatusError::Access);
  const std::uint8_t flags = error_flags();
  const std::uint8_t id_after = option == 0xFF ? 1 : id();
  const std::uint8_t baud_after = option == 0x02 ? baud_rate_code() : 1;
  load_defaults(id_after, baud_after, 250, true);
  reboot();
  return flags;
}

void SimulatedServo::reboot() {
  load_defaults(id(), baud_rate_code(), table_[xs::kReturnDelayTime.address], false);
  stop_profile();
  watchdog_tripped_ = false;
  overload_s_ = 0.0;
  registered_.reset();
  boot_until_s_ = time_s_ + config_.boot_time_s;
  sync_table();
}

void SimulatedServo::ping_data(std::vector<std::uint8_t>& out) const {
  dxl2::append_u16(model_number(), out);
  out.push_back(firmware_version());
}

void SimulatedServo::note_traffic() {
  last_traffic_s_ = time_s_;
}

// ---- Physics -------------------------------------------------------------------------------

bool SimulatedServo::position_mode() const {
  const std::uint8_t mode = table_[xs::kOperatingMode.address];
  return mode == 3 || mode == 4 || mode == 5;
}

double SimulatedServo::target_ticks() const {
  return watchdog_tripped_ ? hold_ticks_ : static_cast<double>(goal_position_ticks());
}

double SimulatedServo::max_velocity_ticks_s() const {
  const double motor = std::min(
      layout_->spec->no_load_rpm * kTicksPerRev / 60.0,
      static_cast<double>(get(table_, xs::kVelocityLimit.address, 4, false)) * kVelocityUnitTicksS);
  const auto profile = get(table_, xs::kProfileVelocity.address, 4, false);
  if (profile == 0) return motor;
  return std::min(motor, static_cast<double>(profile) * kVelocityUnitTicksS);
}

double SimulatedServo::max_accel_ticks_s2() const {
  const auto velocity = get(table_, xs::kProfileVelocity.address, 4, false);
  const auto accel = get(table_, xs::kProfileAcceleration.address, 4, false);
  if (velocity == 0 || accel == 0) return kMotorAccelTicksS2;
  return std::min(kMotorAccelTicksS2, static_cast<double>(accel) * kAccelUnitTicksS2);
}

double SimulatedServo::current_limit_ma() const {
  if (!layout_->spec->current_sensor) return layout_->spec->stall_current_ma;
  return static_cast<double>(get(table_, xs::kCurrentLimit.address, 2, false)) * kCurrentUnitMa;
}

void SimulatedServo::stop_profile() {
  profile_ticks_ = position_ticks_;
  profile_velocity_ = 0.0;
  profile_accel_ = 0.0;
}

bool SimulatedServo::at_rest() const {
  if (forced_overheat_) return false;
  if (!torque_enabled()) return true;
  return table_[xs::kBusWatchdog.address] == 0 && profile_velocity_ == 0.0 &&
         (!position_mode() || profile_ticks_ == target_ticks()) &&
         std::abs(position_ticks_ - profile_ticks_) < 1e-6;
}

void SimulatedServo::latch(std::uint8_t bits) {
  std::uint8_t& status = table_[xs::kHardwareErrorStatus.address];
  status = static_cast<std::uint8_t>(status | bits);
  if ((bits & table_[xs::kShutdown.address]) != 0 && torque_enabled()) {
    table_[xs::kTorqueEnable.address] = 0;
    stop_profile();
  }
}

void SimulatedServo::integrate(double h) {
  time_s_ += h;
  const bool torque = torque_enabled();
  const double old_position = position_ticks_;

  if (!torque) {
    stop_profile();  // the shaft stays where it is
  } else if (!position_mode()) {
    profile_velocity_ = 0.0;
    profile_accel_ = 0.0;
  } else {
    // Time-optimal bounded-acceleration tracking: aim for the fastest velocity that can still
    // brake to the goal (and no faster than lands on it this step), change velocity by at most
    // a*h. A goal changed mid-move starts from the present profile velocity, so the velocity
    // stays continuous. Semi-implicit Euler keeps the discrete braking inside the continuous
    // braking curve, so the profile neither overshoots nor hunts around the goal.
    const double goal = target_ticks();
    const double v_max = max_velocity_ticks_s();
    const double a_max = max_accel_ticks_s2();
    const double d = goal - profile_ticks_;
    const double v = profile_velocity_;
    const double speed = std::min({v_max, std::sqrt(2.0 * a_max * std::abs(d)), std::abs(d) / h});
    const double v_want = std::copysign(speed, d);
    const double v_new = v + std::clamp(v_want - v, -a_max * h, a_max * h);
    const double p_new = profile_ticks_ + v_new * h;
    const double left = goal - p_new;
    const bool crossed = left * d <= 0.0 || std::abs(left) < 1e-6;
    if (crossed && std::abs(v_new) <= a_max * h * 1.0001) {
      profile_ticks_ = goal;
      profile_velocity_ = 0.0;
      profile_accel_ = (0.0 - v) / h;
    } else {
      profile_ticks_ = p_new;
      profile_velocity_ = v_new;
      profile_accel_ = (v_new - v) / h;
    }
  }

  if (torque) {
    position_ticks_ += (profile_ticks_ - position_ticks_) * (1.0 - std::exp(-h / kFollowingLagS));
  }
  velocity_ticks_s_ = (position_ticks_ - old_position) / h;
  current_ma_ = torque ? load_ma_ + kAccelMaPerTickS2 * profile_accel_ +
                             kErrorMaPerTick * (profile_ticks_ - position_ticks_)
                       : 0.0;

  const double amps = current_ma_ / 1000.0;
  double heating = kHeatCPerA2S * amps * amps - (temperature_c_ - ambient_c_) / kCoolingTauS;
  if (forced_overheat_) heating += kForcedHeatCPerS;
  temperature_c_ += heating * h;
  const double temperature_limit = table_[xs::kTemperatureLimit.address];
  if (forced_overheat_ && temperature_c_ > temperature_limit + kForcedOvershootC) {
    forced_overheat_ = false;
  }

  std::uint8_t errors = 0;
  if (static_cast<double>(std::llround(temperature_c_)) > temperature_limit) {
    errors |= static_cast<std::uint8_t>(dxl2::HardwareError::Overheating);
  }
  if (std::abs(current_ma_) > current_limit_ma()) {
    overload_s_ += h;
    if (overload_s_ > kOverloadS)
      errors |= static_cast<std::uint8_t>(dxl2::HardwareError::Overload);
  } else {
    overload_s_ = 0.0;
  }
  const auto volts_10 = std::llround(input_voltage_v_ * 10.0);
  if (volts_10 > get(table_, xs::kMaxVoltageLimit.address, 2, false) ||
      volts_10 < get(table_, xs::kMinVoltageLimit.address, 2, false)) {
    errors |= static_cast<std::uint8_t>(dxl2::HardwareError::InputVoltage);
  }
  if (errors != 0) latch(errors);

  const std::uint8_t watchdog = table_[xs::kBusWatchdog.address];
  if (torque_enabled() && !watchdog_tripped_ && watchdog != 0 && watchdog != kWatchdogTripped &&
      time_s_ - last_traffic_s_ > watchdog * kWatchdogUnitS) {
    watchdog_tripped_ = true;
    hold_ticks_ = profile_ticks_;
    profile_velocity_ = 0.0;
    table_[xs::kBusWatchdog.address] = kWatchdogTripped;
  }
}

void SimulatedServo::step(double dt_s) {
  if (!(dt_s > 0.0)) return;
  double remaining = dt_s;
  while (remaining > 1e-12) {
    const double h = std::min(remaining, at_rest() ? kRestStepS : kMaxStepS);
    integrate(h);
    remaining -= h;
  }
  // 53 random bits -> [0, 1): the same on every platform, unlike the standard distributions.
  const double unit = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
  noise_ma_ = (2.0 * unit - 1.0) * kNoiseMa;
  sync_table();
}

void SimulatedServo::sync_table() {
  const ModelSpec& spec = *layout_->spec;
  const bool torque = torque_enabled();
  put(table_, kRealtimeTick, 2, std::llround(time_s_ * 1000.0) % 32768);

  const double current = (torque ? current_ma_ : 0.0) + noise_ma_;
  if (spec.current_sensor) {
    put(table_, xs::kPresentCurrent.address, 2, round_to(current / kCurrentUnitMa, -32768, 32767));
  } else {
    // Present Load: 0.1 % of the stall current.
    put(table_, xs::kPresentCurrent.address, 2,
        round_to(current / spec.stall_current_ma * 1000.0, -1000, 1000));
  }
  put(table_, xs::kPresentVelocity.address, 4,
      round_to(velocity_ticks_s_ / kVelocityUnitTicksS, kI32Min, kI32Max));
  put(table_, xs::kPresentPosition.address, 4, round_to(position_ticks_, kI32Min, kI32Max));
  put(table_, kVelocityTrajectory, 4,
      round_to(profile_velocity_ / kVelocityUnitTicksS, kI32Min, kI32Max));
  put(table_, kPositionTrajectory, 4, round_to(profile_ticks_, kI32Min, kI32Max));
  put(table_, xs::kPresentInputVoltage.address, 2, round_to(input_voltage_v_ * 10.0, 0, 0xFFFF));
  put(table_, xs::kPresentTemperature.address, 1, round_to(temperature_c_, 0, 255));

  const double no_load = spec.no_load_rpm * kTicksPerRev / 60.0;
  const auto pwm_limit = get(table_, kPwmLimit, 2, false);
  put(table_, kPresentPwm, 2,
      torque ? round_to(885.0 * (velocity_ticks_s_ / no_load + current / spec.stall_current_ma),
                        -pwm_limit, pwm_limit)
             : 0);

  const bool profiling =
      torque && position_mode() && (profile_velocity_ != 0.0 || profile_ticks_ != target_ticks());
  const double threshold =
      static_cast<double>(get(table_, kMovingThreshold, 4, false)) * kVelocityUnitTicksS;
  table_[xs::kMoving.address] = profiling || std::abs(velocity_ticks_s_) > threshold ? 1 : 0;
  std::uint8_t status = 0;
  if (!profiling && std::abs(target_ticks() - position_ticks_) <= kInPositionTicks) status |= 0x01;
  if (profiling) status |= 0x02;
  const auto velocity = get(table_, xs::kProfileVelocity.address, 4, false);
  const auto accel = get(table_, xs::kProfileAcceleration.address, 4, false);
  // Bits 4-5, profile type: 3 trapezoidal, 1 rectangular, 0 step (no profile).
  if (velocity != 0) status |= accel != 0 ? 0x30 : 0x10;
  table_[xs::kMovingStatus.address] = status;
}

// ---- State -----------------------------------------------------------------------------------

std::uint16_t SimulatedServo::model_number() const {
  return dxl2::decode_u16(table_, xs::kModelNumber.address);
}

std::uint8_t SimulatedServo::firmware_version() const {
  return table_[xs::kFirmwareVersion.address];
}

double SimulatedServo::return_delay_s() const {
  return table_[xs::kReturnDelayTime.address] * kReturnDelayUnitS;
}

std::uint8_t SimulatedServo::status_return_level() const {
  return table_[xs::kStatusReturnLevel.address];
}

std::uint8_t SimulatedServo::hardware_error_status() const {
  return table_[xs::kHardwareErrorStatus.address];
}

std::int32_t SimulatedServo::goal_position_ticks() const {
  return dxl2::decode_i32(table_, xs::kGoalPosition.address);
}

std::int32_t SimulatedServo::present_position_ticks() const {
  return dxl2::decode_i32(table_, xs::kPresentPosition.address);
}

std::int32_t SimulatedServo::present_velocity_units() const {
  return dxl2::decode_i32(table_, xs::kPresentVelocity.address);
}

std::int16_t SimulatedServo::present_current_units() const {
  return dxl2::decode_i16(table_, xs::kPresentCurrent.address);
}

std::uint8_t SimulatedServo::present_temperature_c() const {
  return table_[xs::kPresentTemperature.address];
}

// ---- Fault injection -------------------------------------------------------------------------

void SimulatedServo::force_overheat() {
  forced_overheat_ = true;
}

void SimulatedServo::set_load_ma(double load_ma) {
  load_ma_ = load_ma;
}

void SimulatedServo::set_ambient_c(double ambient_c) {
  ambient_c_ = ambient_c;
}

void SimulatedServo::set_temperature_c(double temperature_c) {
  temperature_c_ = temperature_c;
  sync_table();
}

void SimulatedServo::set_input_voltage_v(double volts) {
  input_voltage_v_ = volts;
  sync_table();
}

void SimulatedServo::set_present_position(std::int32_t ticks) {
  position_ticks_ = ticks;
  velocity_ticks_s_ = 0.0;
  stop_profile();
  sync_table();
}

void SimulatedServo::inject_hardware_error(std::uint8_t bits) {
  latch(bits);
  sync_table();
}

}  // namespace snake::sim
