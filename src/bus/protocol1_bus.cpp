// The Protocol 1.0 bus's wire and whole-bus writes (torque, goals), its single-servo calls and what
// Protocol 1.0 lacks (Bus Watchdog, REBOOT); the feedback read is in protocol1_feedback.cpp, the
// scan, configuration and reconnect in protocol1_scan.cpp.
#include "snake/bus/protocol1_bus.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "protocol1_detail.hpp"

namespace snake {

using namespace protocol1_detail;

namespace {

const ServoModelInfo& protocol1_model(const RobotModel& robot) {
  const ServoModelInfo* model = servo_model_named(robot.servo_model);
  if (model == nullptr || model->protocol_version != 1.0) {
    throw std::invalid_argument("Protocol1Bus: servo model '" + robot.servo_model +
                                "' does not speak Protocol 1.0");
  }
  return *model;
}

}  // namespace

Protocol1Bus::Protocol1Bus(const RobotModel& robot, TransportOpener opener, BusClock clock,
                           DynamixelBusOptions options)
    : robot_(robot),
      model_(protocol1_model(robot)),
      opener_(std::move(opener)),
      clock_(std::move(clock)),
      options_(options),
      info_(robot.module_count()),
      feedback_(robot.module_count()),
      answered_(robot.module_count()),
      raw_ticks_(robot.module_count(), 0),
      rx_(512) {
  for (const ModuleSpec& m : robot.modules) ids_.push_back(static_cast<std::uint8_t>(m.servo_id));
  for (ServoFeedback& f : feedback_) f.current_sensed = false;
  tx_.reserve(dxl1::kMaxPacketBytes);
  data_.reserve(dxl1::kMaxPacketBytes);
  bulk_.reserve(robot.module_count());
}

std::string Protocol1Bus::describe() const {
  return transport_name_.empty() ? "no bus" : transport_name_ + " (Protocol 1.0)";
}

double Protocol1Bus::wire_s(std::size_t bytes) const {
  const int baud = transport_ ? transport_->baud() : robot_.baud;
  return static_cast<double>(bytes) * 10.0 / static_cast<double>(baud);
}

double Protocol1Bus::reply_timeout_s(std::size_t reply_bytes, std::size_t repliers) const {
  std::uint8_t delay = 0;
  for (const ServoInfo& i : info_) delay = std::max(delay, i.return_delay);
  return wire_s(tx_.size()) + wire_s(reply_bytes) +
         static_cast<double>(repliers) * static_cast<double>(delay) * 2e-6 +
         options_.reply_margin_s;
}

BusResult Protocol1Bus::fault(std::string message) {
  if (health_.connected) ++health_.faults;
  health_.connected = false;
  link_up_ = false;
  for (ServoFeedback& f : feedback_) f.stale = true;
  return {BusStatus::Fault, std::move(message)};
}

std::size_t Protocol1Bus::module_of(std::uint8_t id) const {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (ids_[n] == id) return n;
  }
  return ids_.size();
}

std::uint32_t Protocol1Bus::goal_ticks(std::size_t module, double joint_deg) const {
  // Callers check finiteness first; a non-finite angle would still never become a tick value.
  return model_.checked_goal_ticks(robot_.joint_to_servo_deg(module, joint_deg))
      .value_or(static_cast<std::uint32_t>(model_.units.centre_tick));
}

double Protocol1Bus::joint_deg(std::size_t module, std::int32_t ticks) const {
  return robot_.servo_to_joint_deg(module, model_.ticks_to_deg(ticks));
}

BusResult Protocol1Bus::read_once(std::size_t module, ControlItem item,
                                  std::vector<std::uint8_t>& data, double extra_timeout_s) {
  data.clear();
  tx_.clear();
  dxl1::encode_read(ids_[module], static_cast<std::uint8_t>(item.address),
                    static_cast<std::uint8_t>(item.size), tx_);
  std::uint8_t error = 0;
  bool answered = false;
  if (!transact(1, reply_timeout_s(kStatusOverhead + item.size, 1) + extra_timeout_s,
                [&](const dxl1::PacketView& p) {
                  if (p.id != ids_[module] || p.params.size() != item.size) return false;
                  answered = true;
                  error = p.error();
                  data.assign(p.params.begin(), p.params.end());
                  return true;
                })) {
    return fault("the bus failed: " + transport_name_);
  }
  if (!answered) return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  if ((error & dxl1::error_bit::kRequest) != 0) {
    return {BusStatus::Partial,
            "id " + std::to_string(ids_[module]) + ": " + dxl1::describe_error(error)};
  }
  return BusResult::success();
}

BusResult Protocol1Bus::read_retried(std::size_t module, ControlItem item,
                                     std::vector<std::uint8_t>& data) {
  BusResult r;
  for (int attempt = 0; attempt < kScanAttempts; ++attempt) {
    r = read_once(module, item, data);
    if (r.status != BusStatus::Partial || r.message.rfind("no reply", 0) != 0) break;
  }
  return r;
}

BusResult Protocol1Bus::write_once(std::size_t module, ControlItem item, std::uint32_t value) {
  std::array<std::uint8_t, 4> bytes{};
  for (std::size_t i = 0; i < item.size && i < bytes.size(); ++i) {
    bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
  tx_.clear();
  dxl1::encode_write(ids_[module], static_cast<std::uint8_t>(item.address),
                     std::span<const std::uint8_t>(bytes.data(), item.size), tx_);
  std::uint8_t error = 0;
  bool answered = false;
  if (!transact(1, reply_timeout_s(kStatusOverhead, 1), [&](const dxl1::PacketView& p) {
        if (p.id != ids_[module] || !p.params.empty()) return false;
        answered = true;
        error = p.error();
        return true;
      })) {
    return fault("the bus failed: " + transport_name_);
  }
  if (!answered) return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  if ((error & dxl1::error_bit::kRequest) != 0) {
    return {BusStatus::Partial, "id " + std::to_string(ids_[module]) + " refused a write to " +
                                    std::to_string(item.address) + ": " +
                                    dxl1::describe_error(error)};
  }
  return BusResult::success();
}

BusResult Protocol1Bus::sync_write(ControlItem item, std::span<const std::uint32_t> values) {
  data_.clear();
  for (std::uint32_t v : values) {
    for (std::size_t i = 0; i < item.size; ++i)
      data_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  tx_.clear();
  if (!dxl1::encode_sync_write(
          static_cast<std::uint8_t>(item.address), static_cast<std::uint8_t>(item.size),
          std::span<const std::uint8_t>(ids_.data(), values.size()), data_, tx_)) {
    return {BusStatus::Fault, "cannot encode a SYNC_WRITE"};
  }
  // SYNC_WRITE has no reply: only the transport can fail it.
  if (!transact(0, 0.0, [](const dxl1::PacketView&) { return false; })) {
    return fault("writing to the bus failed: " + transport_name_);
  }
  return BusResult::success();
}

BusResult Protocol1Bus::sync_write_all(ControlItem item, std::uint32_t value) {
  const std::vector<std::uint32_t> values(ids_.size(), value);
  return sync_write(item, values);
}

BusResult Protocol1Bus::confirm_torque(bool on, std::vector<std::uint8_t>& unconfirmed) {
  // Protocol 1.0 has no SYNC_READ: one READ of Torque Enable per servo, written again (one
  // SYNC_WRITE) while some do not agree.
  std::vector<int> value(ids_.size(), -1);
  auto agreed = [&] {
    return std::all_of(value.begin(), value.end(), [&](int v) { return v >= 0 && (v != 0) == on; });
  };
  for (int attempt = 0; attempt < kScanAttempts && !agreed(); ++attempt) {
    if (attempt > 0) {
      const BusResult again = sync_write_all(model_.items.torque_enable, on ? 1u : 0u);
      if (!again.ok()) return again;
    }
    for (std::size_t n = 0; n < ids_.size(); ++n) {
      if (value[n] >= 0 && (value[n] != 0) == on) continue;
      const BusResult r = read_once(n, model_.items.torque_enable, data_);
      if (r.status == BusStatus::Fault) return r;
      if (r.ok() && data_.size() == 1) value[n] = data_[0];
    }
  }
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (value[n] >= 0) feedback_[n].torque_enabled = value[n] != 0;
    // Unknown after asking for torque on counts as off: never claim torque on a limp joint.
    if (value[n] < 0 && on) feedback_[n].torque_enabled = false;
    if (value[n] < 0 || (value[n] != 0) != on) unconfirmed.push_back(ids_[n]);
  }
  return BusResult::success();
}

BusResult Protocol1Bus::set_torque(bool on) {
  if (!health_.connected) return {BusStatus::Fault, "the bus is not open"};
  if (on) {
    // Goal = present before torque: a servo must never lunge to a stale goal. Every position
    // must have been read in this call and be plausible; a lost reply is asked for again.
    std::vector<std::uint8_t> fresh(ids_.size(), 0);
    for (int attempt = 0; attempt < kScanAttempts; ++attempt) {
      if (std::all_of(fresh.begin(), fresh.end(), [](std::uint8_t f) { return f != 0; })) break;
      const BusResult r = read_feedback(last_now_s_);
      if (r.status == BusStatus::Fault) return r;
      for (std::size_t n = 0; n < ids_.size(); ++n) {
        if (answered_[n] && !feedback_[n].implausible) fresh[n] = 1;
      }
    }
    std::vector<std::uint8_t> unknown, implausible;
    std::vector<std::uint32_t> goals;
    for (std::size_t n = 0; n < ids_.size(); ++n) {
      if (feedback_[n].implausible) {
        implausible.push_back(ids_[n]);
      } else if (!fresh[n]) {
        unknown.push_back(ids_[n]);
      }
      goals.push_back(static_cast<std::uint32_t>(raw_ticks_[n]));
    }
    if (!implausible.empty()) {
      return {BusStatus::Partial, "torque stays off: implausible position from ids " +
                                      id_list(implausible) + " (see the scan)"};
    }
    if (!unknown.empty()) {
      return {BusStatus::Partial,
              "torque stays off: no fresh position from ids " + id_list(unknown)};
    }
    std::vector<std::uint8_t> wheel;
    for (std::size_t n = 0; n < ids_.size(); ++n) {
      if (info_[n].wheel_mode) wheel.push_back(ids_[n]);
    }
    if (!wheel.empty()) {
      return {BusStatus::Partial, "torque stays off: ids " + id_list(wheel) +
                                      " are in wheel mode (CW and CCW Angle Limit 0)"};
    }
    const BusResult r = sync_write(model_.items.goal_position, goals);
    if (!r.ok()) return r;
  }
  BusResult r = sync_write_all(model_.items.torque_enable, on ? 1u : 0u);
  if (!r.ok()) return r;
  std::vector<std::uint8_t> unconfirmed;
  r = confirm_torque(on, unconfirmed);
  if (!r.ok()) return r;
  if (!unconfirmed.empty()) {
    return {BusStatus::Partial, on ? "torque did not come on at ids " + id_list(unconfirmed) +
                                         " (no reply, or an overload or overheating keeps it off)"
                                   : "torque off not confirmed by ids " + id_list(unconfirmed)};
  }
  return BusResult::success();
}

BusResult Protocol1Bus::write_goals(std::span<const double> goal_deg) {
  if (!health_.connected) return {BusStatus::Fault, "the bus is not open"};
  const std::size_t n = std::min(goal_deg.size(), ids_.size());
  // Defence in depth: a non-finite goal must never become a tick value.
  for (std::size_t m = 0; m < n; ++m) {
    if (!std::isfinite(goal_deg[m])) {
      return {BusStatus::Fault,
              "goal of module " + std::to_string(m) + " is not a finite number: no goals sent"};
    }
  }
  const std::size_t size = model_.items.goal_position.size;
  data_.clear();
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t ticks = goal_ticks(m, goal_deg[m]);  // clamped to the model's range
    for (std::size_t i = 0; i < size; ++i)
      data_.push_back(static_cast<std::uint8_t>(ticks >> (8 * i)));
  }
  tx_.clear();
  if (!dxl1::encode_sync_write(static_cast<std::uint8_t>(model_.items.goal_position.address),
                               static_cast<std::uint8_t>(size),
                               std::span<const std::uint8_t>(ids_.data(), n), data_, tx_)) {
    return {BusStatus::Fault, "cannot encode the goals"};
  }
  if (!transact(0, 0.0, [](const dxl1::PacketView&) { return false; })) {
    return fault("writing goals failed: " + transport_name_);
  }
  return BusResult::success();
}

BusResult Protocol1Bus::set_bus_watchdog(double timeout_s) {
  if (!std::isfinite(timeout_s) || timeout_s < 0.0) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", timeout_s);
    return {BusStatus::Fault, std::string("Bus Watchdog timeout ") + text +
                                  " s is not a finite, non-negative number: nothing sent"};
  }
  // Nothing to clear with 0: there is no watchdog stop on these servos.
  if (timeout_s == 0.0) return BusResult::success();
  return {BusStatus::Partial,
          "Protocol 1.0 servos have no Bus Watchdog: their firmware cannot stop them when the "
          "console is lost"};
}

BusResult Protocol1Bus::reboot(std::size_t module) {
  std::string why;
  start_reboot(module, clock_(), why);
  return {health_.connected ? BusStatus::Partial : BusStatus::Fault, why};
}

bool Protocol1Bus::start_reboot(std::size_t module, double now_s, std::string& why) {
  (void)now_s;
  if (module >= ids_.size()) {
    why = "there is no module " + std::to_string(module);
  } else if (!health_.connected) {
    why = "the bus is not open";
  } else {
    why = "servo id " + std::to_string(ids_[module]) +
          " speaks Protocol 1.0, which has no REBOOT: to clear an overload or overheating, "
          "remove its cause (let it cool), then switch its torque on again (servo.torque, or "
          "arm); a power cycle clears it too";
  }
  return false;
}

std::optional<BusResult> Protocol1Bus::step_reboot(double now_s) {
  (void)now_s;
  return std::nullopt;  // no reboot is ever under way
}

std::string Protocol1Bus::refusal(std::size_t module) const {
  if (module >= ids_.size()) return "there is no module " + std::to_string(module);
  if (!health_.connected) return "the bus is not open";
  return "";
}

BusResult Protocol1Bus::ping(std::size_t module, PingReply& reply) {
  if (std::string why = refusal(module); !why.empty()) return {BusStatus::Fault, why};
  tx_.clear();
  dxl1::encode_ping(ids_[module], tx_);
  const double start = std::max(clock_(), wire_busy_until_s_);
  double answered_at = -1.0;
  if (!transact(1, reply_timeout_s(kStatusOverhead, 1), [&](const dxl1::PacketView& p) {
        if (p.id != ids_[module] || !p.params.empty()) return false;
        answered_at = clock_();
        return true;
      })) {
    return fault("the bus failed: " + transport_name_);
  }
  if (answered_at < 0.0) {
    return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  }
  reply.round_trip_s = answered_at - start;
  // A Protocol 1.0 PING reply carries no data: the model and firmware are read at address 0.
  const BusResult r = read_once(module, ControlItem{0, 3}, data_);
  if (!r.ok()) return r;
  reply.model_number = dxl1::decode_u16(data_, 0);
  reply.firmware = data_[2];
  return BusResult::success();
}

BusResult Protocol1Bus::set_led(std::size_t module, bool on) {
  if (std::string why = refusal(module); !why.empty()) return {BusStatus::Fault, why};
  const BusResult r = write_once(module, model_.items.led, on ? 1u : 0u);
  if (r.ok()) feedback_[module].led_on = on;
  return r;
}

BusResult Protocol1Bus::set_servo_torque(std::size_t module, bool on) {
  if (std::string why = refusal(module); !why.empty()) return {BusStatus::Fault, why};
  const std::string who = "servo id " + std::to_string(ids_[module]);
  if (on) {
    if (info_[module].wheel_mode) {
      return {BusStatus::Partial, who + " is in wheel mode: torque stays off"};
    }
    std::fill(answered_.begin(), answered_.end(), 0);
    bool fresh = false;
    for (int attempt = 0; attempt < kScanAttempts && !fresh; ++attempt) {
      if (!read_servo(module, last_now_s_) && !usable()) {
        return fault("the bus failed: " + transport_name_);
      }
      fresh = answered_[module] && !feedback_[module].implausible;
    }
    if (!fresh)
      return {BusStatus::Partial, who + ": no fresh, plausible position: torque stays off"};
    const BusResult g = write_once(module, model_.items.goal_position,
                                   static_cast<std::uint32_t>(raw_ticks_[module]));
    if (!g.ok()) return g;
  }
  BusResult r = write_once(module, model_.items.torque_enable, on ? 1u : 0u);
  if (r.status == BusStatus::Fault) return r;
  const BusResult back = read_retried(module, model_.items.torque_enable, data_);
  if (back.status == BusStatus::Fault) return back;
  if (back.ok() && data_.size() == 1) {
    feedback_[module].torque_enabled = data_[0] != 0;
  } else if (on) {
    feedback_[module].torque_enabled = false;
  }
  if (!back.ok() || feedback_[module].torque_enabled != on) {
    return {BusStatus::Partial, who + " did not confirm torque " + (on ? "on" : "off")};
  }
  return r;
}

void Protocol1Bus::close() {
  reset_reconnect();
  transport_.reset();
  link_up_ = false;
  health_.connected = false;
}

}  // namespace snake
