// One simulated servo at the protocol level: reads, writes with the firmware's access rules,
// REBOOT and FACTORY_RESET, and its state accessors and fault injection (physics:
// servo_physics.cpp).
#include "snake/sim/simulated_servo.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <initializer_list>
#include <optional>
#include <span>
#include <stdexcept>
#include <utility>
#include <vector>

#include "servo_internals.hpp"
#include "snake/bus/protocol.hpp"

namespace snake::sim {

using namespace internal;

namespace {

using dxl2::StatusError;

std::uint8_t code(StatusError error) {
  return static_cast<std::uint8_t>(error);
}

bool is_indirect_data(std::uint16_t address) {
  return address >= xs.indirect_data_1.address &&
         address < xs.indirect_data_1.address + xs.indirect_count;
}

}  // namespace

// ---- Free functions ------------------------------------------------------------------------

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
      layout_(&layout_for(model_named(config.model))),
      rng_(noise_seed),
      profile_ticks_(config.initial_position_ticks),
      position_ticks_(config.initial_position_ticks),
      temperature_c_(config.ambient_c),
      ambient_c_(config.ambient_c),
      load_ma_(config.load_ma),
      input_voltage_v_(config.input_voltage_v) {
  config_.model = layout_->spec->name;  // the table's own string: never dangles
  if (!std::isfinite(config.heat_scale) || config.heat_scale < 0.0) {
    throw std::invalid_argument("SimulatedServo: heat_scale must be a finite number >= 0");
  }
  if (!std::isfinite(config.ambient_c)) {
    throw std::invalid_argument("SimulatedServo: ambient_c must be finite");
  }
  load_defaults(config.id, config.baud_rate_code.value_or(3), config.return_delay_2us, true);
  sync_table();
}

void SimulatedServo::load_defaults(std::uint8_t id, std::uint8_t baud_code,
                                   std::uint8_t return_delay_2us, bool eeprom_too) {
  for (const Item& item : layout_->items) {
    if (eeprom_too || item.address >= xs.ram_start) {
      put(table_, item.address, item.size, item.initial);
    }
  }
  if (eeprom_too) {
    table_[xs.firmware_version.address] = config_.firmware_version;
    table_[xs.id.address] = id;
    table_[xs.baud_rate.address] = baud_code;
    table_[xs.return_delay_time.address] = return_delay_2us;
  }
  put(table_, xs.goal_position.address, 4, std::llround(position_ticks_));
}

std::uint16_t SimulatedServo::resolve(std::uint16_t address) const {
  if (!is_indirect_data(address)) return address;
  const auto n = static_cast<std::uint16_t>(address - xs.indirect_data_1.address);
  const std::uint16_t target = dxl2::decode_u16(table_, xs.indirect_address_1.address + 2u * n);
  return target >= xs.ram_start && target < kControlTableSize ? target : address;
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
  const ServoModelInfo& spec = *layout_->spec;
  const auto limit = [&](std::uint16_t address, std::uint16_t size) {
    return get(table, address, size, false);
  };
  switch (item_address) {
    case xs.operating_mode.address:
      return value <= 31 && (spec.features.operating_modes &
                             operating_mode_bit(static_cast<int>(value))) != 0
                 ? StatusError::None
                 : StatusError::DataRange;
    case xs.goal_position.address: {
      if (watchdog_tripped_) return StatusError::DataRange;
      if (table[xs.operating_mode.address] == 3) {
        const std::int64_t lo = limit(xs.min_position_limit.address, 4);
        const std::int64_t hi = limit(xs.max_position_limit.address, 4);
        return value < lo || value > hi ? StatusError::DataLimit : StatusError::None;
      }
      break;
    }
    case xs.goal_velocity.address:
      if (watchdog_tripped_) return StatusError::DataRange;
      return std::abs(value) > limit(xs.velocity_limit.address, 4) ? StatusError::DataLimit
                                                                   : StatusError::None;
    case xs.goal_current.address:
      if (watchdog_tripped_) return StatusError::DataRange;
      return std::abs(value) > limit(xs.current_limit.address, 2) ? StatusError::DataLimit
                                                                  : StatusError::None;
    case xs.goal_pwm.address:
      if (watchdog_tripped_) return StatusError::DataRange;
      return std::abs(value) > limit(xs.pwm_limit.address, 2) ? StatusError::DataLimit
                                                              : StatusError::None;
    case xs.bus_watchdog.address:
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

  const std::uint8_t old_torque = table_[xs.torque_enable.address];
  table_ = next;
  apply_side_effects(touched, old_torque);
  sync_table();
  return error_flags();
}

void SimulatedServo::apply_side_effects(const std::array<bool, kControlTableSize>& touched,
                                        std::uint8_t old_torque) {
  std::uint8_t& torque = table_[xs.torque_enable.address];
  if (touched[xs.torque_enable.address] && torque != old_torque) {
    if (torque != 0) {
      if ((hardware_error_status() & table_[xs.shutdown.address]) != 0) {
        torque = 0;  // the firmware keeps torque off until REBOOT
      } else {
        stop_profile();  // the profile starts from where the shaft is
        last_traffic_s_ = time_s_;
      }
    } else {
      stop_profile();
    }
  }
  if (touched[xs.bus_watchdog.address]) {
    if (table_[xs.bus_watchdog.address] == 0) watchdog_tripped_ = false;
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
  table_[xs.registered_instruction.address] = 1;
  return error_flags();
}

void SimulatedServo::action() {
  if (!registered_) return;
  const std::vector<std::uint8_t> pending = std::move(*registered_);
  registered_.reset();
  table_[xs.registered_instruction.address] = 0;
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
  load_defaults(id(), baud_rate_code(), table_[xs.return_delay_time.address], false);
  stop_profile();
  watchdog_tripped_ = false;
  overload_s_ = 0.0;
  registered_.reset();
  boot_until_s_ = time_s_ + config_.boot_time_s.value_or(layout_->spec->motor.boot_time_s);
  sync_table();
}

void SimulatedServo::ping_data(std::vector<std::uint8_t>& out) const {
  dxl2::append_u16(model_number(), out);
  out.push_back(firmware_version());
}

void SimulatedServo::note_traffic() {
  last_traffic_s_ = time_s_;
}

// ---- State -----------------------------------------------------------------------------------

const ServoModelInfo& SimulatedServo::model() const {
  return *layout_->spec;
}

std::uint16_t SimulatedServo::model_number() const {
  return dxl2::decode_u16(table_, xs.model_number.address);
}

std::uint8_t SimulatedServo::firmware_version() const {
  return table_[xs.firmware_version.address];
}

double SimulatedServo::return_delay_s() const {
  return table_[xs.return_delay_time.address] * kReturnDelayUnitS;
}

std::uint8_t SimulatedServo::status_return_level() const {
  return table_[xs.status_return_level.address];
}

std::uint8_t SimulatedServo::hardware_error_status() const {
  return table_[xs.hardware_error_status.address];
}

std::int32_t SimulatedServo::goal_position_ticks() const {
  return dxl2::decode_i32(table_, xs.goal_position.address);
}

std::int32_t SimulatedServo::present_position_ticks() const {
  return dxl2::decode_i32(table_, xs.present_position.address);
}

std::int32_t SimulatedServo::present_velocity_units() const {
  return dxl2::decode_i32(table_, xs.present_velocity.address);
}

std::int16_t SimulatedServo::present_current_units() const {
  return dxl2::decode_i16(table_, xs.present_current.address);
}

std::uint8_t SimulatedServo::present_temperature_c() const {
  return table_[xs.present_temperature.address];
}

// ---- Fault injection -------------------------------------------------------------------------

void SimulatedServo::force_overheat() {
  forced_overheat_ = true;
}

void SimulatedServo::set_load_ma(double load_ma) {
  load_ma_ = load_ma;
}

void SimulatedServo::set_body_load_ma(double load_ma) {
  body_load_ma_ = std::isfinite(load_ma) ? load_ma : 0.0;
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

void SimulatedServo::clear_hardware_errors() {
  table_[xs.hardware_error_status.address] = 0;
  overload_s_ = 0.0;
  sync_table();
}

}  // namespace snake::sim
