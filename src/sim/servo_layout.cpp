// The simulated servo's control-table layout per model, built from the servo-model table:
// which bytes are which item, who may write them, their ranges and factory values.
#include <stdexcept>
#include <string>

#include "servo_internals.hpp"

namespace snake::sim::internal {

namespace {

ModelLayout make_layout(const ServoModelInfo& m) {
  constexpr Access RO = Access::ReadOnly;
  constexpr Access E = Access::Eeprom;
  constexpr Access R = Access::Ram;
  const ControlTable& t = m.items;
  const ServoRanges& r = m.ranges;
  const ServoFactory& f = m.factory;
  ModelLayout layout;
  layout.spec = &m;
  std::vector<Item>& v = layout.items;
  const auto add = [&](ControlItem item, Access access, bool is_signed, std::int64_t min,
                       std::int64_t max, std::int64_t initial) {
    // An item the model lacks (size 0) is a reserved address: ignored on write, reads 0.
    if (item.present())
      v.push_back({item.address, item.size, access, is_signed, min, max, initial});
  };
  add(t.model_number, RO, false, 0, 0xFFFF, m.model_number);
  add(t.model_information, RO, false, 0, 0, 0);
  add(t.firmware_version, RO, false, 0, 255, 0);
  add(t.id, E, false, 0, dxl2::kMaxServoId, f.id);
  add(t.baud_rate, E, false, 0, 7, f.baud_rate_code);
  add(t.return_delay_time, E, false, 0, r.return_delay_max, f.return_delay_2us);
  add(t.drive_mode, E, false, 0, 13, 0);                     // bits 0, 2 and 3
  add(t.operating_mode, E, false, 0, 16, f.operating_mode);  // also checked against the modes
  add(t.secondary_id, E, false, 0, 255, 255);
  add(t.protocol_type, E, false, 1, 2, 2);              // stored only
  add(t.homing_offset, E, true, -1044479, 1044479, 0);  // stored only
  add(t.moving_threshold, E, false, 0, r.velocity_limit_max, 10);
  add(t.temperature_limit, E, false, 0, r.temperature_limit_max, f.temperature_limit_c);
  add(t.max_voltage_limit, E, false, r.voltage_limit_min, r.voltage_limit_max, f.max_voltage_limit);
  add(t.min_voltage_limit, E, false, r.voltage_limit_min, r.voltage_limit_max, f.min_voltage_limit);
  add(t.pwm_limit, E, false, 0, r.pwm_limit_max, r.pwm_limit_max);
  add(t.current_limit, E, false, 0, r.present_current_abs_max, f.current_limit);
  add(t.velocity_limit, E, false, 0, r.velocity_limit_max, f.velocity_limit);
  add(t.max_position_limit, E, false, r.position_min_ticks, r.position_max_ticks,
      r.position_max_ticks);
  add(t.min_position_limit, E, false, r.position_min_ticks, r.position_max_ticks,
      r.position_min_ticks);
  add(t.shutdown, E, false, 0, 255, f.shutdown);
  add(t.torque_enable, R, false, 0, 1, 0);
  add(t.led, R, false, 0, 1, 0);
  add(t.status_return_level, R, false, 0, 2, 2);
  add(t.registered_instruction, RO, false, 0, 1, 0);
  add(t.hardware_error_status, RO, false, 0, 255, 0);
  add(t.velocity_i_gain, R, false, 0, 16383, f.velocity_i_gain);
  add(t.velocity_p_gain, R, false, 0, 16383, f.velocity_p_gain);
  add(t.position_d_gain, R, false, 0, 16383, 0);
  add(t.position_i_gain, R, false, 0, 16383, 0);
  add(t.position_p_gain, R, false, 0, 16383, f.position_p_gain);
  add(t.feedforward_2nd_gain, R, false, 0, 16383, 0);
  add(t.feedforward_1st_gain, R, false, 0, 16383, 0);
  // 0..127 writable; 255 (-1) only as the firmware's "tripped" mark.
  add(t.bus_watchdog, R, false, 0, r.bus_watchdog_max, 0);
  add(t.goal_pwm, R, true, -r.pwm_limit_max, r.pwm_limit_max, r.pwm_limit_max);
  add(t.goal_current, R, true, -r.present_current_abs_max, r.present_current_abs_max,
      f.current_limit);
  add(t.goal_velocity, R, true, -static_cast<std::int64_t>(r.velocity_limit_max),
      r.velocity_limit_max, 0);
  add(t.profile_acceleration, R, false, 0, r.profile_max, 0);
  add(t.profile_velocity, R, false, 0, r.profile_max, 0);
  add(t.goal_position, R, true, -r.extended_position_ticks, r.extended_position_ticks, 0);
  for (const ControlItem item : {t.realtime_tick, t.moving, t.moving_status,
                                 t.present_input_voltage, t.present_temperature, t.backup_ready}) {
    add(item, RO, false, 0, 0, 0);
  }
  for (const ControlItem item :
       {t.present_pwm, t.present_current, t.present_velocity, t.present_position,
        t.velocity_trajectory, t.position_trajectory}) {
    add(item, RO, true, 0, 0, 0);
  }
  for (std::uint16_t n = 0; n < t.indirect_count; ++n) {
    // Factory: Indirect Address n points at Indirect Data n, so the data bytes are plain storage.
    v.push_back({static_cast<std::uint16_t>(t.indirect_address_1.address + 2 * n), 2, R, false,
                 t.ram_start, static_cast<std::int64_t>(kControlTableSize - 1),
                 t.indirect_data_1.address + n});
  }
  for (std::uint16_t n = 0; n < t.indirect_count; ++n) {
    v.push_back(
        {static_cast<std::uint16_t>(t.indirect_data_1.address + n), 1, R, false, 0, 255, 0});
  }
  layout.item_at.fill(-1);
  for (std::size_t i = 0; i < v.size(); ++i) {
    for (std::uint16_t b = 0; b < v[i].size; ++b) {
      layout.item_at[v[i].address + b] = static_cast<std::int16_t>(i);
    }
  }
  return layout;
}

/// Whether a model's table is the X-series layout this file's constants address (an item may
/// be missing, never moved).
bool has_xseries_layout(const ControlTable& t) {
  const ControlTable& x = kXSeriesControlTable;
  const auto same = [](ControlItem a, ControlItem b) { return !a.present() || a == b; };
  return same(t.current_limit, x.current_limit) && same(t.goal_current, x.goal_current) &&
         t.torque_enable == x.torque_enable && t.goal_position == x.goal_position &&
         t.present_position == x.present_position && t.bus_watchdog == x.bus_watchdog &&
         t.present_current == x.present_current && t.indirect_data_1 == x.indirect_data_1 &&
         t.end() == kControlTableSize;
}

}  // namespace

const ServoModelInfo& model_named(std::string_view name) {
  const ServoModelInfo* model = servo_model_named(name);
  if (model == nullptr)
    throw std::invalid_argument("unknown servo model '" + std::string(name) + "'");
  if (!has_xseries_layout(model->items)) {
    throw std::invalid_argument("servo model '" + std::string(name) +
                                "' is not laid out as an X-series servo");
  }
  return *model;
}

/// The layout of `model`, built once per model of the table.
const ModelLayout& layout_for(const ServoModelInfo& model) {
  static const std::vector<ModelLayout> layouts = [] {
    std::vector<ModelLayout> all;
    for (const ServoModelInfo& m : servo_models()) all.push_back(make_layout(m));
    return all;
  }();
  for (const ModelLayout& layout : layouts) {
    if (layout.spec->model_number == model.model_number) return layout;
  }
  throw std::invalid_argument("no simulated layout for servo model " + std::string(model.name));
}

}  // namespace snake::sim::internal
