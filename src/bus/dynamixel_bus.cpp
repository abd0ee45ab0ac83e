// The Dynamixel bus's transactions and whole-bus writes (torque, goals, Bus Watchdog); the
// per-cycle feedback read is in dynamixel_feedback.cpp, the scan in dynamixel_scan.cpp, reboot
// and reconnect steps in dynamixel_recovery.cpp.
#include "snake/bus/dynamixel_bus.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "dynamixel_detail.hpp"
#include "snake/bus/xseries_units.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {
namespace {

namespace xs = dxl2::xseries;
using namespace dynamixel_detail;

constexpr double kWatchdogUnitS = 0.02;
constexpr int kMaxWatchdogUnits = 127;

}  // namespace

DynamixelBus::DynamixelBus(const RobotModel& robot, TransportOpener opener, BusClock clock,
                           DynamixelBusOptions options)
    : robot_(robot),
      opener_(std::move(opener)),
      clock_(std::move(clock)),
      options_(options),
      parser_(dxl2::Accept::Status),
      info_(robot.module_count()),
      feedback_(robot.module_count()),
      answered_(robot.module_count()),
      rx_(512),
      raw_ticks_(robot.module_count(), 0) {
  for (const ModuleSpec& m : robot.modules) ids_.push_back(static_cast<std::uint8_t>(m.servo_id));
  tx_.reserve(dxl2::kMaxPacketBytes);
  data_.reserve(robot.module_count() * 4);
  blocks_.reserve(robot.module_count());
  missing_.reserve(robot.module_count());
}

std::string DynamixelBus::describe() const {
  return transport_name_.empty() ? "no bus" : transport_name_;
}

double DynamixelBus::wire_s(std::size_t bytes) const {
  // UART 8N1: ten bits per byte.
  const int baud = transport_ ? transport_->baud() : robot_.baud;
  return static_cast<double>(bytes) * 10.0 / static_cast<double>(baud);
}

double DynamixelBus::reply_timeout_s(std::size_t reply_bytes, std::size_t repliers) const {
  std::uint8_t delay = 0;
  for (const ServoInfo& i : info_) delay = std::max(delay, i.return_delay);
  const double return_delay_s = static_cast<double>(delay) * 2e-6;
  return wire_s(tx_.size()) + wire_s(reply_bytes) + static_cast<double>(repliers) * return_delay_s +
         options_.reply_margin_s;
}

double DynamixelBus::wire_time_per_cycle_s() const {
  const std::size_t n = ids_.size();
  const std::size_t length = compact_ ? kCompactFastLength : kBlockLength;
  const std::size_t write = 14 + 5 * n;  // SYNC_WRITE of 4-byte goals
  const std::size_t request = 14 + n;    // FAST_SYNC_READ instruction
  const std::size_t reply = 8 + n * (length + 4);
  return wire_s(write + request + reply);
}

BusResult DynamixelBus::fault(std::string message) {
  if (health_.connected) ++health_.faults;
  health_.connected = false;
  link_up_ = false;
  for (ServoFeedback& f : feedback_) f.stale = true;
  return {BusStatus::Fault, std::move(message)};
}

bool DynamixelBus::send() {
  if (!usable()) return false;
  const TransportStatus status = transport_->write(tx_);
  if (status == TransportStatus::Ok) health_.bytes_sent += tx_.size();
  return status == TransportStatus::Ok;
}

bool DynamixelBus::drain(double quiet_s, double max_s) {
  const double give_up = clock_() + max_s;
  for (;;) {
    const double wait = std::min(quiet_s, give_up - clock_());
    if (wait <= 0.0) break;
    std::size_t n = 0;
    const TransportStatus status = transport_->read(rx_, micros(wait), n);
    if (status == TransportStatus::Disconnected || status == TransportStatus::Error) {
      fault("the bus failed: " + transport_name_);
      return false;
    }
    if (n == 0) break;
    health_.bytes_received += n;
    parser_.feed(std::span<const std::uint8_t>(rx_.data(), n),
                 [&](const dxl2::PacketView&) { ++health_.stray_replies; });
  }
  parser_.reset();
  return true;
}

std::size_t DynamixelBus::module_of(std::uint8_t id) const {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (ids_[n] == id) return n;
  }
  return ids_.size();
}

BusResult DynamixelBus::read_one(std::size_t module, dxl2::ControlItem item,
                                 std::vector<std::uint8_t>& data) {
  BusResult r;
  for (int attempt = 0; attempt < kScanAttempts; ++attempt) {
    r = read_one_once(module, item, data);
    if (r.status != BusStatus::Partial || r.message.rfind("no reply", 0) != 0) break;
  }
  return r;
}

BusResult DynamixelBus::read_one_once(std::size_t module, dxl2::ControlItem item,
                                      std::vector<std::uint8_t>& data) {
  data.clear();
  tx_.clear();
  dxl2::encode_read(ids_[module], item.address, item.size, tx_);
  std::uint8_t error = 0;
  bool answered = false;
  if (!transact(1, reply_timeout_s(kStatusOverhead + item.size, 1), [&](const dxl2::PacketView& p) {
        if (p.id != ids_[module] || p.params().size() != item.size) return false;
        answered = true;
        error = p.error();
        data.assign(p.params().begin(), p.params().end());
        return true;
      })) {
    return fault("bus failed");
  }
  if (!answered) return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  if (dxl2::status_error(error) != dxl2::StatusError::None) {
    return {BusStatus::Partial,
            "id " + std::to_string(ids_[module]) + ": " + dxl2::describe_status_error(error)};
  }
  return BusResult::success();
}

BusResult DynamixelBus::write_one_once(std::size_t module, dxl2::ControlItem item,
                                       std::uint32_t value) {
  std::array<std::uint8_t, 4> bytes{};
  for (std::size_t i = 0; i < item.size && i < 4; ++i) {
    bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
  return write_bytes_once(
      module, item.address,
      std::span<const std::uint8_t>(bytes.data(), std::min<std::size_t>(item.size, 4)));
}

BusResult DynamixelBus::write_bytes_once(std::size_t module, std::uint16_t address,
                                         std::span<const std::uint8_t> bytes) {
  tx_.clear();
  if (!dxl2::encode_write(ids_[module], address, bytes, tx_)) {
    return {BusStatus::Fault, "cannot encode a write"};
  }
  std::uint8_t error = 0;
  bool answered = false;
  if (!transact(1, reply_timeout_s(kStatusOverhead, 1), [&](const dxl2::PacketView& p) {
        if (p.id != ids_[module] || !p.params().empty()) return false;
        answered = true;
        error = p.error();
        return true;
      })) {
    return fault("bus failed");
  }
  if (!answered) return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  if (dxl2::status_error(error) != dxl2::StatusError::None) {
    return {BusStatus::Partial, "id " + std::to_string(ids_[module]) + " refused a write to " +
                                    std::to_string(address) + ": " +
                                    dxl2::describe_status_error(error)};
  }
  return BusResult::success();
}

bool DynamixelBus::indirect_able(std::size_t module) const {
  if (!options_.compact_feedback) return false;
  const ServoModelInfo* model = servo_model_numbered(info_[module].model_number);
  return model != nullptr && model->features.indirect_addressing;
}

BusResult DynamixelBus::sync_write(dxl2::ControlItem item,
                                   const std::vector<std::uint32_t>& values) {
  data_.clear();
  for (std::uint32_t v : values) {
    for (std::size_t i = 0; i < item.size; ++i) {
      data_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
    }
  }
  tx_.clear();
  if (!dxl2::encode_sync_write(item.address, item.size, ids_, data_, tx_)) {
    return {BusStatus::Fault, "cannot encode a SYNC_WRITE"};
  }
  // SYNC_WRITE has no reply: only the transport can fail it.
  if (!transact(0, 0.0, [](const dxl2::PacketView&) { return false; })) {
    return fault("writing to the bus failed: " + transport_name_);
  }
  return BusResult::success();
}

BusResult DynamixelBus::sync_write_all(dxl2::ControlItem item, std::uint32_t value) {
  return sync_write(item, std::vector<std::uint32_t>(ids_.size(), value));
}

BusResult DynamixelBus::confirm_torque(bool on, std::vector<std::uint8_t>& unconfirmed) {
  // Torque Enable as each servo reports it, -1 while unknown. A lost reply (or a SYNC_WRITE a
  // servo did not take) is asked again: write and read back until all agree or attempts run out.
  std::vector<int> value(ids_.size(), -1);
  std::vector<std::uint8_t> seen(ids_.size(), 0);
  auto agreed = [&] {
    return std::all_of(value.begin(), value.end(), [&](int v) { return v >= 0 && (v != 0) == on; });
  };
  for (int attempt = 0; attempt < kScanAttempts && !agreed(); ++attempt) {
    if (attempt > 0) {
      const BusResult again = sync_write_all(xs::kTorqueEnable, on ? 1u : 0u);
      if (!again.ok()) return again;
    }
    tx_.clear();
    if (!dxl2::encode_sync_read(xs::kTorqueEnable.address, 1, ids_, tx_)) {
      return {BusStatus::Fault, "cannot encode SYNC_READ"};
    }
    std::fill(seen.begin(), seen.end(), 0);
    if (!transact(ids_.size(), reply_timeout_s(ids_.size() * (kStatusOverhead + 1), ids_.size()),
                  [&](const dxl2::PacketView& p) {
                    const std::size_t m = module_of(p.id);
                    if (p.is_fast_status() || p.params().size() != 1 || m >= ids_.size() ||
                        seen[m]) {
                      return false;
                    }
                    seen[m] = 1;
                    value[m] = p.params()[0];
                    return true;
                  })) {
      return fault("the bus failed: " + transport_name_);
    }
  }
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (value[n] >= 0) feedback_[n].torque_enabled = value[n] != 0;
    // Unknown after asking for torque on counts as off: claiming torque on a limp joint is the
    // failure this flag exists to prevent.
    if (value[n] < 0 && on) feedback_[n].torque_enabled = false;
    if (value[n] < 0 || (value[n] != 0) != on) unconfirmed.push_back(ids_[n]);
  }
  return BusResult::success();
}

BusResult DynamixelBus::set_torque(bool on) {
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
      goals.push_back(xunits::goal_ticks(robot_.joint_to_servo_deg(n, feedback_[n].position_deg)));
    }
    if (!implausible.empty()) {
      return {BusStatus::Partial, "torque stays off: implausible position from ids " +
                                      id_list(implausible) + " (see the scan)"};
    }
    if (!unknown.empty()) {
      return {BusStatus::Partial,
              "torque stays off: no fresh position from ids " + id_list(unknown)};
    }
    // A watchdog stop makes Goal Position read-only until Bus Watchdog is written 0.
    BusResult r = sync_write_all(xs::kBusWatchdog, 0);
    if (!r.ok()) return r;
    r = sync_write(xs::kGoalPosition, goals);
    if (!r.ok()) return r;
  }
  BusResult r = sync_write_all(xs::kTorqueEnable, on ? 1u : 0u);
  if (!r.ok()) return r;
  std::vector<std::uint8_t> unconfirmed;
  r = confirm_torque(on, unconfirmed);
  if (!r.ok()) return r;
  if (!unconfirmed.empty()) {
    return {BusStatus::Partial, on ? "torque did not come on at ids " + id_list(unconfirmed) +
                                         " (no reply, or a latched hardware error keeps it off)"
                                   : "torque off not confirmed by ids " + id_list(unconfirmed)};
  }
  return BusResult::success();
}

BusResult DynamixelBus::set_bus_watchdog(double timeout_s) {
  if (!std::isfinite(timeout_s) || timeout_s < 0.0) {
    return {BusStatus::Fault, "Bus Watchdog timeout " + seconds_text(timeout_s) +
                                  " s is not a finite, non-negative number: nothing sent"};
  }
  // Rounded up to whole 20 ms units (the tolerance keeps 0.1 s at 5 units); any positive
  // timeout is at least one unit, never "off".
  const double units =
      timeout_s > 0.0 ? std::max(1.0, std::ceil(timeout_s / kWatchdogUnitS - 1e-9)) : 0.0;
  if (units > kMaxWatchdogUnits) {
    return {BusStatus::Fault, "Bus Watchdog timeout " + seconds_text(timeout_s) +
                                  " s is beyond 127 units of 20 ms (2.54 s): nothing sent"};
  }
  if (!health_.connected) return {BusStatus::Fault, "the bus is not open"};
  // 0 first: it clears a watchdog stop, which the firmware keeps (refusing goal writes) until 0
  // is written; a new value on a stopped servo would be refused.
  BusResult r = sync_write_all(xs::kBusWatchdog, 0);
  if (!r.ok() || units == 0.0) return r;
  return sync_write_all(xs::kBusWatchdog, static_cast<std::uint32_t>(units));
}

BusResult DynamixelBus::write_goals(std::span<const double> goal_deg) {
  if (!health_.connected) return {BusStatus::Fault, "the bus is not open"};
  const BusResult encoded = encode_goals(goal_deg);
  if (!encoded.ok()) return encoded;
  if (!transact(0, 0.0, [](const dxl2::PacketView&) { return false; })) {
    return fault("writing goals failed: " + transport_name_);
  }
  return BusResult::success();
}

void DynamixelBus::close() {
  reset_reconnect();
  reboot_phase_ = RebootPhase::None;
  transport_.reset();
  link_up_ = false;
  health_.connected = false;
}

}  // namespace snake
