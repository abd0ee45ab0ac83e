// The Dynamixel bus's single-servo operator calls: PING, LED, one servo's torque, and the
// control-table read of the detail view (one block per step).
#include <algorithm>
#include <array>
#include <cstring>
#include <string>

#include "dynamixel_detail.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {

namespace xs = dxl2::xseries;
using namespace dynamixel_detail;

namespace {

/// The blocks servo.inspect reads: identity, then limits with the state items of the EEPROM's
/// end and the RAM's start, then the Bus Watchdog through the present values.
struct Block {
  std::uint16_t address;
  std::uint16_t length;
};
constexpr std::array<Block, 3> kInspectBlocks{{
    {kTable.model_number.address,
     static_cast<std::uint16_t>(kTable.operating_mode.address + 1 - kTable.model_number.address)},
    {kTable.temperature_limit.address,
     static_cast<std::uint16_t>(kTable.hardware_error_status.address + 1 -
                                kTable.temperature_limit.address)},
    {kTable.bus_watchdog.address, static_cast<std::uint16_t>(kTable.present_temperature.address +
                                                             1 - kTable.bus_watchdog.address)},
}};
constexpr std::size_t kImageBytes =
    static_cast<std::size_t>(kTable.present_temperature.address) + 1;
static_assert(kInspectBlocks[0].length == 12 && kInspectBlocks[1].length == 40 &&
                  kInspectBlocks[2].length == 49,
              "the detail view's three READs");

bool in_blocks(ControlItem item) {
  return std::any_of(kInspectBlocks.begin(), kInspectBlocks.end(), [&](const Block& b) {
    return item.address >= b.address && item.address + item.size <= b.address + b.length;
  });
}

std::int64_t raw_value(const std::vector<std::uint8_t>& image, ControlItem item, bool is_signed) {
  std::uint64_t raw = 0;
  for (std::uint16_t b = 0; b < item.size; ++b) {
    raw |= static_cast<std::uint64_t>(image[item.address + b]) << (8 * b);
  }
  if (is_signed && item.size < 8) {
    const std::uint64_t sign = std::uint64_t{1} << (8 * item.size - 1);
    if ((raw & sign) != 0) raw |= ~((sign << 1) - 1);
  }
  return static_cast<std::int64_t>(raw);
}

void set_error(ServoDetails& d, std::string_view text) {
  const std::size_t n = std::min(text.size(), d.error.size() - 1);
  std::memcpy(d.error.data(), text.data(), n);
  d.error[n] = '\0';
}

}  // namespace

std::string DynamixelBus::refusal(std::size_t module) const {
  if (module >= ids_.size()) return "there is no module " + std::to_string(module);
  if (!health_.connected) return "the bus is not open";
  return {};
}

BusResult DynamixelBus::ping(std::size_t module, PingReply& reply) {
  if (std::string why = refusal(module); !why.empty()) return {BusStatus::Fault, why};
  tx_.clear();
  dxl2::encode_ping(ids_[module], tx_);
  // The request leaves once the wire is free (a goal write may still be on it).
  const double start = std::max(clock_(), wire_busy_until_s_);
  double answered_at = -1.0;
  if (!transact(1, reply_timeout_s(kPingReplyBytes, 1) + kFactoryReturnDelayS,
                [&](const dxl2::PacketView& p) {
                  if (p.id != ids_[module] || p.params().size() != 3) return false;
                  answered_at = clock_();
                  reply.model_number = dxl2::decode_u16(p.params(), 0);
                  reply.firmware = p.params()[2];
                  return true;
                })) {
    return fault("the bus failed: " + transport_name_);
  }
  if (answered_at < 0.0) {
    return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  }
  reply.round_trip_s = std::max(0.0, answered_at - start);
  return BusResult::success();
}

BusResult DynamixelBus::set_led(std::size_t module, bool on) {
  if (std::string why = refusal(module); !why.empty()) return {BusStatus::Fault, why};
  const BusResult r = write_one_once(module, xs::kLed, on ? 1u : 0u);
  if (r.ok()) feedback_[module].led_on = on;
  return r;
}

BusResult DynamixelBus::set_servo_torque(std::size_t module, bool on) {
  if (std::string why = refusal(module); !why.empty()) return {BusStatus::Fault, why};
  ServoFeedback& f = feedback_[module];
  const std::string who = "id " + std::to_string(ids_[module]);
  if (on) {
    // Goal = present before torque, from a reading taken now: a servo must never lunge to a
    // stale goal (it may have been turned by hand while limp).
    BusResult r = read_one(module, xs::kPresentPosition, data_);
    if (!r.ok()) {
      f.torque_enabled = false;
      return {r.status, "torque stays off: no fresh position (" + r.message + ")"};
    }
    const std::int32_t ticks = dxl2::decode_i32(data_, 0);
    if (!plausible_ticks(ticks)) {
      f.torque_enabled = false;
      return {BusStatus::Partial, "torque stays off: " + who + " reports position " +
                                      std::to_string(ticks) + " ticks, outside one turn"};
    }
    r = write_one_once(module, xs::kGoalPosition, static_cast<std::uint32_t>(ticks));
    if (!r.ok()) {
      f.torque_enabled = false;
      return {r.status, "torque stays off: goal = present refused (" + r.message + ")"};
    }
  }
  const BusResult written = write_one_once(module, xs::kTorqueEnable, on ? 1u : 0u);
  if (written.status == BusStatus::Fault) return written;
  // Read back what the servo has now (a latched hardware error keeps torque off whatever was
  // written): the flag follows the servo, not the request.
  const BusResult read = read_one(module, xs::kTorqueEnable, data_);
  if (read.status == BusStatus::Fault) return read;
  if (!read.ok() || data_.empty()) {
    // Unknown: claiming torque on a limp joint is the failure the flag exists to prevent; after
    // asking for off, it may still hold, so the last known value stays.
    if (on) f.torque_enabled = false;
    return {BusStatus::Partial, "torque " + std::string(on ? "on" : "off") + " not confirmed by " +
                                    who + ": " + read.message};
  }
  f.torque_enabled = data_[0] != 0;
  if (f.torque_enabled != on) {
    return {BusStatus::Partial,
            on ? "torque did not come on at " + who + " (a latched hardware error keeps it off)"
               : "torque did not go off at " + who};
  }
  return BusResult::success();
}

bool DynamixelBus::start_inspect(std::size_t module, double now_s, std::string& why) {
  (void)now_s;
  why = refusal(module);
  if (!why.empty()) return false;
  inspecting_ = true;
  inspect_module_ = module;
  inspect_block_ = 0;
  inspect_attempts_ = 0;
  inspect_image_.assign(kImageBytes, 0);
  return true;
}

std::optional<BusResult> DynamixelBus::step_inspect(double now_s, ServoDetails& details) {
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
  const Block& b = kInspectBlocks[inspect_block_];
  const BusResult r = read_one_once(m, ControlItem{b.address, b.length}, data_);
  if (r.status == BusStatus::Fault) return finish(r);
  if (!r.ok()) {
    // A lost reply is asked for again next tick, as often as a scan asks.
    const bool lost = r.message.rfind("no reply", 0) == 0;
    if (lost && ++inspect_attempts_ < kScanAttempts) return std::nullopt;
    return finish(r);
  }
  std::copy(data_.begin(), data_.end(), inspect_image_.begin() + b.address);
  inspect_attempts_ = 0;
  if (++inspect_block_ < kInspectBlocks.size()) return std::nullopt;
  return finish(BusResult::success());
}

void DynamixelBus::fill_details(std::size_t module, double now_s, ServoDetails& d) const {
  // The servo's own model when the scan knows it (its units, its items), else the profile's.
  const ServoModelInfo* model = servo_model_numbered(info_[module].model_number);
  if (model == nullptr) model = servo_model_named(robot_.servo_model);
  if (model == nullptr) model = &default_servo_model();
  d.module = static_cast<int>(module);
  d.read_at_s = now_s;
  d.ok = true;
  d.count = 0;
  for (const InspectItem& item : inspect_items()) {
    const ControlItem where = model->items.*item.item;
    if (!where.present() || !in_blocks(where) || d.count == d.values.size()) continue;
    const std::int64_t raw = raw_value(inspect_image_, where, item.is_signed);
    d.values[d.count++] = {inspect_name(*model, item), inspect_value(*model, item, raw),
                           inspect_unit(*model, item)};
  }
}

}  // namespace snake
