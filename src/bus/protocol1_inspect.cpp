// The Protocol 1.0 bus's control-table read for the detail view (servo.inspect): one READ of the
// whole table, listed under the e-manual's names in the program's units.
#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "protocol1_detail.hpp"
#include "snake/bus/protocol1_bus.hpp"

namespace snake {

using namespace protocol1_detail;

namespace {

/// How one item of the list converts.
enum class Shown : std::uint8_t {
  Count,
  BaudRate,     ///< bps = 2000000 / (value + 1)
  ReturnDelay,  ///< 2 us units, in us
  Celsius,
  Volt,         ///< 0.1 V
  Position,     ///< ticks, as the servo angle from its centre
  Speed,        ///< Moving Speed units in deg/s
  SignedSpeed,  ///< sign-magnitude Present Speed in deg/s
  SignedLoad,   ///< sign-magnitude Present Load in %
};

struct P1Item {
  std::string_view name;
  ControlItem ControlTable::*item;
  Shown shown;
};

using T = ControlTable;
constexpr std::array kItems{
    P1Item{"Model Number", &T::model_number, Shown::Count},
    P1Item{"Firmware Version", &T::firmware_version, Shown::Count},
    P1Item{"ID", &T::id, Shown::Count},
    P1Item{"Baud Rate", &T::baud_rate, Shown::BaudRate},
    P1Item{"Return Delay Time", &T::return_delay_time, Shown::ReturnDelay},
    P1Item{"CW Angle Limit", &T::min_position_limit, Shown::Position},
    P1Item{"CCW Angle Limit", &T::max_position_limit, Shown::Position},
    P1Item{"Temperature Limit", &T::temperature_limit, Shown::Celsius},
    P1Item{"Min Voltage Limit", &T::min_voltage_limit, Shown::Volt},
    P1Item{"Max Voltage Limit", &T::max_voltage_limit, Shown::Volt},
    P1Item{"Status Return Level", &T::status_return_level, Shown::Count},
    P1Item{"Alarm Shutdown", &T::shutdown, Shown::Count},
    P1Item{"Torque Enable", &T::torque_enable, Shown::Count},
    P1Item{"LED", &T::led, Shown::Count},
    P1Item{"Goal Position", &T::goal_position, Shown::Position},
    P1Item{"Moving Speed", &T::profile_velocity, Shown::Speed},
    P1Item{"Present Position", &T::present_position, Shown::Position},
    P1Item{"Present Speed", &T::present_velocity, Shown::SignedSpeed},
    P1Item{"Present Load", &T::present_current, Shown::SignedLoad},
    P1Item{"Present Voltage", &T::present_input_voltage, Shown::Volt},
    P1Item{"Present Temperature", &T::present_temperature, Shown::Celsius},
    P1Item{"Moving", &T::moving, Shown::Count},
};

std::string_view unit_of(Shown shown) {
  switch (shown) {
    case Shown::Count:
      return "";
    case Shown::BaudRate:
      return "bps";
    case Shown::ReturnDelay:
      return "us";
    case Shown::Celsius:
      return "C";
    case Shown::Volt:
      return "V";
    case Shown::Position:
      return "deg";
    case Shown::Speed:
    case Shown::SignedSpeed:
      return "deg/s";
    case Shown::SignedLoad:
      return "%";
  }
  return "";
}

double value_of(const ServoModelInfo& m, Shown shown, std::uint16_t raw) {
  const ServoUnits& u = m.units;
  switch (shown) {
    case Shown::Count:
      return raw;
    case Shown::BaudRate:
      return 2000000.0 / (raw + 1.0);
    case Shown::ReturnDelay:
      return raw * u.return_delay_s_per_unit * 1e6;
    case Shown::Celsius:
      return raw * u.temperature_c_per_unit;
    case Shown::Volt:
      return raw * u.voltage_v_per_unit;
    case Shown::Position:
      return m.ticks_to_deg(raw);
    case Shown::Speed:
      return raw * u.deg_s_per_velocity_unit();
    case Shown::SignedSpeed:
      return dxl1::decode_signed10(raw) * u.deg_s_per_velocity_unit();
    case Shown::SignedLoad:
      return dxl1::decode_signed10(raw) * u.load_percent_per_unit;
  }
  return raw;
}

void set_error(ServoDetails& d, std::string_view text) {
  const std::size_t n = std::min(text.size(), d.error.size() - 1);
  std::memcpy(d.error.data(), text.data(), n);
  d.error[n] = '\0';
}

}  // namespace

bool Protocol1Bus::start_inspect(std::size_t module, double now_s, std::string& why) {
  (void)now_s;
  why = refusal(module);
  if (!why.empty()) return false;
  inspecting_ = true;
  inspect_module_ = module;
  inspect_attempts_ = 0;
  return true;
}

std::optional<BusResult> Protocol1Bus::step_inspect(double now_s, ServoDetails& details) {
  if (!inspecting_) return std::nullopt;
  const std::size_t m = inspect_module_;
  auto finish = [&](BusResult r) -> std::optional<BusResult> {
    inspecting_ = false;
    details = ServoDetails{};
    details.module = static_cast<int>(m);
    details.read_at_s = now_s;
    if (r.ok()) {
      fill_details(m, now_s, details);
    } else {
      set_error(details, r.message);
    }
    return r;
  };
  if (!health_.connected) return finish({BusStatus::Fault, "the bus is not open"});
  const BusResult r = read_once(m, ControlItem{0, model_.items.end()}, data_);
  if (r.status == BusStatus::Fault) return finish(r);
  if (!r.ok()) {
    const bool lost = r.message.rfind("no reply", 0) == 0;
    if (lost && ++inspect_attempts_ < kScanAttempts) return std::nullopt;
    return finish(r);
  }
  inspect_image_ = data_;
  return finish(BusResult::success());
}

void Protocol1Bus::fill_details(std::size_t module, double now_s, ServoDetails& d) const {
  d.module = static_cast<int>(module);
  d.read_at_s = now_s;
  d.ok = true;
  d.count = 0;
  for (const P1Item& item : kItems) {
    const ControlItem where = model_.items.*item.item;
    if (!where.present() || where.address + where.size > inspect_image_.size()) continue;
    if (d.count == d.values.size()) break;
    const std::uint16_t raw = where.size == 2 ? dxl1::decode_u16(inspect_image_, where.address)
                                              : inspect_image_[where.address];
    d.values[d.count++] = {item.name, value_of(model_, item.shown, raw), unit_of(item.shown)};
  }
}

}  // namespace snake
