#include "snake/bus/dynamixel_bus.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "snake/bus/xseries_units.hpp"
#include "snake/model/servo_model.hpp"

namespace snake {
namespace {

namespace xs = dxl2::xseries;

/// Present Current (126) through Present Temperature (146): everything the console shows, in one
/// contiguous block so one read per cycle gets it all.
constexpr std::uint16_t kBlockAddress = 126;
constexpr std::uint16_t kBlockLength = 21;
constexpr std::size_t kCurrentOffset = 0;
constexpr std::size_t kVelocityOffset = 2;
constexpr std::size_t kPositionOffset = 6;
constexpr std::size_t kVoltageOffset = 18;
constexpr std::size_t kTemperatureOffset = 20;

constexpr std::size_t kStatusOverhead = 11;  ///< header, id, LEN, 0x55, ERR, CRC
constexpr std::size_t kPingReplyBytes = kStatusOverhead + 3;
constexpr std::uint8_t kPositionMode = 3;
constexpr std::uint8_t kFirstFastFirmware = 45;
/// After a FAST reply goes missing, SYNC_READ for this many cycles before trying FAST again, so a
/// bus with a silent servo does not pay for a failed FAST read every cycle.
constexpr int kFastBackoffCycles = 100;
constexpr double kMovingDegS = 1.5;
constexpr int kScanAttempts = 3;

bool supports_fast_read(std::uint16_t model, std::uint8_t firmware) {
  // X430 and X540 (model numbers 1000..1200) from firmware 45; not MX (2.0) or older firmware.
  return model >= 1000 && model < 1200 && firmware >= kFirstFastFirmware;
}

std::string id_list(const std::vector<std::uint8_t>& ids) {
  std::string out;
  for (std::uint8_t id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

std::chrono::microseconds micros(double seconds) {
  return std::chrono::microseconds(static_cast<std::int64_t>(std::ceil(seconds * 1e6)));
}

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
      rx_(512) {
  for (const ModuleSpec& m : robot.modules) ids_.push_back(static_cast<std::uint8_t>(m.servo_id));
  tx_.reserve(dxl2::kMaxPacketBytes);
  data_.reserve(robot.module_count() * 4);
  blocks_.reserve(robot.module_count());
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
  const std::size_t write = 14 + 5 * n;  // SYNC_WRITE of 4-byte goals
  const std::size_t request = 14 + n;    // FAST_SYNC_READ instruction
  const std::size_t reply = 8 + n * (kBlockLength + 4);
  return wire_s(write + request + reply);
}

BusResult DynamixelBus::fault(std::string message) {
  if (health_.connected) ++health_.faults;
  health_.connected = false;
  for (ServoFeedback& f : feedback_) f.stale = true;
  return {BusStatus::Fault, std::move(message)};
}

bool DynamixelBus::send() {
  if (!transport_ || !health_.connected) return false;
  const TransportStatus status = transport_->write(tx_);
  return status == TransportStatus::Ok;
}

template <typename OnStatus>
bool DynamixelBus::transact(std::size_t expected, double timeout_s, OnStatus&& on_status) {
  // Whatever is left from an earlier transaction (a late reply) must not pass for this one's.
  transport_->discard_input();
  parser_.reset();
  // write() returns once the bytes are queued: a packet sent just before (the goals' SYNC_WRITE)
  // may still be on the wire, and this one goes out after it. At 57600 baud a 16-servo SYNC_WRITE
  // takes 16 ms, far more than the reply margin.
  const double start = std::max(clock_(), wire_busy_until_s_);
  if (!send()) return false;
  wire_busy_until_s_ = start + wire_s(tx_.size());
  ++health_.transactions;
  if (expected == 0) return true;
  const std::uint64_t crc_before = parser_.stats().crc_errors;
  const double deadline = start + timeout_s;
  std::size_t received = 0;
  while (received < expected) {
    const double remaining = deadline - clock_();
    if (remaining <= 0.0) break;
    std::size_t n = 0;
    const TransportStatus status = transport_->read(rx_, micros(remaining), n);
    if (status == TransportStatus::Disconnected || status == TransportStatus::Error) return false;
    parser_.feed(std::span<const std::uint8_t>(rx_.data(), n), [&](const dxl2::PacketView& p) {
      ++received;
      ++health_.replies;
      on_status(p);
    });
  }
  health_.crc_errors += parser_.stats().crc_errors - crc_before;
  if (received < expected) ++health_.timeouts;
  return true;
}

std::size_t DynamixelBus::module_of(std::uint8_t id) const {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (ids_[n] == id) return n;
  }
  return ids_.size();
}

ScanReport DynamixelBus::open() {
  ScanReport report;
  report.servos_expected = ids_.size();
  std::string error;
  transport_ = opener_(error);
  if (!transport_) {
    health_.connected = false;
    report.error(error.empty() ? "cannot open the bus" : error);
    return report;
  }
  transport_name_ = transport_->describe();
  health_.connected = true;

  const auto expected_model = find_servo_model(robot_.servo_model);
  std::vector<std::uint8_t> missing;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    ServoInfo& info = info_[n];
    info = ServoInfo{};
    const std::uint64_t crc_before = parser_.stats().crc_errors;
    // A lost reply is not a missing servo: ask again before saying so.
    for (int attempt = 0; attempt < kScanAttempts && !info.found; ++attempt) {
      tx_.clear();
      dxl2::encode_ping(ids_[n], tx_);
      if (!transact(1, reply_timeout_s(kPingReplyBytes, 1) + 250 * 2e-6,
                    [&](const dxl2::PacketView& p) {
                      if (p.id != ids_[n] || p.params().size() < 3) return;
                      info.found = true;
                      info.model_number = dxl2::decode_u16(p.params(), 0);
                      info.firmware = p.params()[2];
                    })) {
        report.error("the bus failed while scanning: " + transport_name_);
        fault("bus failed during the scan");
        return report;
      }
    }
    if (!info.found) {
      missing.push_back(ids_[n]);
      if (parser_.stats().crc_errors > crc_before) {
        report.error("servo id " + std::to_string(ids_[n]) + " (module " + std::to_string(n) +
                     ") gave a garbled reply: two servos with this id, or noise on the bus");
      } else {
        report.error("servo id " + std::to_string(ids_[n]) + " (module " + std::to_string(n) +
                     ") did not answer: check its cable and id");
      }
      continue;
    }
    ++report.servos_found;
    if (expected_model && info.model_number != expected_model->model_number) {
      report.error("servo id " + std::to_string(ids_[n]) + " is model " +
                   std::to_string(info.model_number) + ", but the robot profile says " +
                   std::string(expected_model->name) + " (model " +
                   std::to_string(expected_model->model_number) + ")");
    }
  }

  // Unexpected ids: a broadcast PING makes every servo on the bus answer, in id order.
  std::vector<int> answers(256, 0);
  tx_.clear();
  dxl2::encode_ping(dxl2::kBroadcastId, tx_);
  const double window = 253.0 * (wire_s(kPingReplyBytes) + 250 * 2e-6) + options_.reply_margin_s;
  transact(253, window, [&](const dxl2::PacketView& p) {
    if (p.is_status()) ++answers[p.id];
  });
  for (int id = 0; id <= dxl2::kMaxServoId; ++id) {
    if (answers[static_cast<std::size_t>(id)] == 0) continue;
    const bool listed = module_of(static_cast<std::uint8_t>(id)) < ids_.size();
    if (!listed) {
      report.warning("servo id " + std::to_string(id) +
                     " answered but is not in the robot profile: it will not be driven");
    } else if (answers[static_cast<std::size_t>(id)] > 1) {
      report.error("servo id " + std::to_string(id) + " answered " +
                   std::to_string(answers[static_cast<std::size_t>(id)]) +
                   " times: two servos share this id");
    }
  }

  // Settings that decide whether the loop can run fast and safely.
  std::vector<std::uint8_t> slow_return, wrong_mode;
  fast_supported_ = report.servos_found > 0;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    ServoInfo& info = info_[n];
    if (!info.found) continue;
    fast_supported_ = fast_supported_ && supports_fast_read(info.model_number, info.firmware);
    if (read_one(n, xs::kReturnDelayTime, data_).ok() && !data_.empty()) {
      info.return_delay = data_[0];
      if (info.return_delay != 0) slow_return.push_back(ids_[n]);
    }
    if (read_one(n, xs::kOperatingMode, data_).ok() && !data_.empty() &&
        data_[0] != kPositionMode) {
      wrong_mode.push_back(ids_[n]);
    }
  }
  if (!slow_return.empty()) {
    const std::string us = std::to_string(info_[module_of(slow_return[0])].return_delay * 2);
    if (options_.fix_return_delay) {
      report.info("Return Delay Time is " + us + " us on ids " + id_list(slow_return) +
                  "; setting it to 0");
    } else {
      report.warning("Return Delay Time is " + us + " us on ids " + id_list(slow_return) +
                     ": every cycle waits for it (SYNC_READ once per servo); "
                     "run with --fix-return-delay to set it to 0 (torque off)");
    }
  }
  if (!wrong_mode.empty()) {
    report.warning("ids " + id_list(wrong_mode) +
                   " are not in position mode (3): snake-console sets it (torque off)");
  }
  // The combined FAST reply grows 25 bytes per servo: past 40 servos it is longer than a packet
  // may be.
  const bool fast_fits = 8 + ids_.size() * (kBlockLength + 4) <= dxl2::kMaxPacketBytes;
  if (fast_supported_ && !fast_fits) {
    fast_supported_ = false;
    report.info("more than 40 servos: one FAST_SYNC_READ reply cannot hold them; using SYNC_READ");
  }
  if (report.servos_found > 0 && !fast_supported_ && fast_fits) {
    report.info("some servos lack FAST_SYNC_READ (X-series firmware 45+): using SYNC_READ");
  }
  report.info("found " + std::to_string(report.servos_found) + " of " +
              std::to_string(report.servos_expected) + " servos on " + transport_name_);
  return report;
}

BusResult DynamixelBus::read_one(std::size_t module, dxl2::ControlItem item,
                                 std::vector<std::uint8_t>& data) {
  BusResult r;
  for (int attempt = 0; attempt < kScanAttempts; ++attempt) {
    r = read_one_once(module, item, data);
    if (r.status != BusStatus::Partial) break;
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
        if (p.id != ids_[module] || p.params().size() != item.size) return;
        answered = true;
        error = p.error();
        data.assign(p.params().begin(), p.params().end());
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

BusResult DynamixelBus::write_one(std::size_t module, dxl2::ControlItem item, std::uint32_t value) {
  // Writing the same value again is harmless, so a lost reply is simply asked for again.
  BusResult r;
  for (int attempt = 0; attempt < kScanAttempts; ++attempt) {
    r = write_one_once(module, item, value);
    if (r.status != BusStatus::Partial || r.message.find("no reply") != 0) break;
  }
  return r;
}

BusResult DynamixelBus::write_one_once(std::size_t module, dxl2::ControlItem item,
                                       std::uint32_t value) {
  std::array<std::uint8_t, 4> bytes{};
  for (std::size_t i = 0; i < item.size && i < 4; ++i) {
    bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
  tx_.clear();
  if (!dxl2::encode_write(ids_[module], item.address,
                          std::span<const std::uint8_t>(bytes.data(), item.size), tx_)) {
    return {BusStatus::Fault, "cannot encode a write"};
  }
  std::uint8_t error = 0;
  bool answered = false;
  if (!transact(1, reply_timeout_s(kStatusOverhead, 1), [&](const dxl2::PacketView& p) {
        if (p.id != ids_[module]) return;
        answered = true;
        error = p.error();
      })) {
    return fault("bus failed");
  }
  if (!answered) return {BusStatus::Partial, "no reply from id " + std::to_string(ids_[module])};
  if (dxl2::status_error(error) != dxl2::StatusError::None) {
    return {BusStatus::Partial, "id " + std::to_string(ids_[module]) + " refused a write to " +
                                    std::to_string(item.address) + ": " +
                                    dxl2::describe_status_error(error)};
  }
  return BusResult::success();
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
  if (!transact(0, 0.0, [](const dxl2::PacketView&) {})) {
    return fault("writing to the bus failed: " + transport_name_);
  }
  return BusResult::success();
}

BusResult DynamixelBus::configure_servo(std::size_t module) {
  ServoInfo& info = info_[module];
  if (!info.found) return {BusStatus::Partial, "id " + std::to_string(ids_[module]) + " missing"};
  if (read_one(module, xs::kOperatingMode, data_).ok() && !data_.empty() &&
      data_[0] != kPositionMode) {
    BusResult r = write_one(module, xs::kOperatingMode, kPositionMode);
    if (!r.ok()) return r;
  }
  if (options_.fix_return_delay && info.return_delay != 0) {
    BusResult r = write_one(module, xs::kReturnDelayTime, 0);
    if (!r.ok()) return r;
    info.return_delay = 0;
  }
  // The paper's trapezoidal profiles: the servo itself limits speed and acceleration between
  // goals, a second line of defence behind the console's limiter.
  BusResult r = write_one(module, xs::kProfileVelocity,
                          xunits::profile_velocity_units(robot_.max_joint_speed_deg_s));
  if (!r.ok()) return r;
  return write_one(module, xs::kProfileAcceleration,
                   xunits::profile_acceleration_units(robot_.max_joint_accel_deg_s2));
}

BusResult DynamixelBus::configure() {
  if (!transport_ || !health_.connected) return {BusStatus::Fault, "the bus is not open"};
  BusResult off = set_torque(false);
  if (off.status == BusStatus::Fault) return off;
  BusResult result;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    BusResult r = configure_servo(n);
    if (r.status == BusStatus::Fault) return r;
    if (!r.ok() && result.ok()) result = r;
  }
  return result;
}

BusResult DynamixelBus::set_torque(bool on) {
  if (!transport_ || !health_.connected) return {BusStatus::Fault, "the bus is not open"};
  if (on) {
    // Goal = present before torque: a servo must never lunge to a stale goal. Refuse if any
    // position is unknown.
    // Every position must have been read since now; a lost reply is asked for again.
    const double since = clock_();
    auto all_known = [&] {
      return std::all_of(feedback_.begin(), feedback_.end(), [&](const ServoFeedback& f) {
        return f.ever_read && f.last_ok_s >= since;
      });
    };
    BusResult r;
    for (int attempt = 0; attempt < kScanAttempts && !all_known(); ++attempt) {
      r = read_feedback(clock_());
      if (r.status == BusStatus::Fault) return r;
    }
    std::vector<std::uint8_t> unknown;
    std::vector<std::uint32_t> goals;
    for (std::size_t n = 0; n < ids_.size(); ++n) {
      if (!feedback_[n].ever_read || feedback_[n].last_ok_s < since) unknown.push_back(ids_[n]);
      goals.push_back(xunits::goal_ticks(robot_.joint_to_servo_deg(n, feedback_[n].position_deg)));
    }
    if (!unknown.empty()) {
      return {BusStatus::Partial,
              "torque stays off: no fresh position from ids " + id_list(unknown)};
    }
    r = sync_write(xs::kGoalPosition, goals);
    if (!r.ok()) return r;
  }
  return sync_write(xs::kTorqueEnable, std::vector<std::uint32_t>(ids_.size(), on ? 1u : 0u));
}

BusResult DynamixelBus::write_goals(std::span<const double> goal_deg) {
  if (!transport_ || !health_.connected) return {BusStatus::Fault, "the bus is not open"};
  data_.clear();
  const std::size_t n = std::min(goal_deg.size(), ids_.size());
  for (std::size_t m = 0; m < n; ++m) {
    const std::uint32_t ticks = xunits::goal_ticks(robot_.joint_to_servo_deg(m, goal_deg[m]));
    for (int i = 0; i < 4; ++i) data_.push_back(static_cast<std::uint8_t>(ticks >> (8 * i)));
  }
  tx_.clear();
  if (!dxl2::encode_sync_write(xs::kGoalPosition.address, 4,
                               std::span<const std::uint8_t>(ids_.data(), n), data_, tx_)) {
    return {BusStatus::Fault, "cannot encode the goals"};
  }
  if (!transact(0, 0.0, [](const dxl2::PacketView&) {})) {
    return fault("writing goals failed: " + transport_name_);
  }
  return BusResult::success();
}

void DynamixelBus::apply_block(std::size_t module, std::uint8_t error,
                               std::span<const std::uint8_t> data, double now_s) {
  ServoFeedback& f = feedback_[module];
  const ModuleSpec& spec = robot_.modules[module];
  f.current_ma = xunits::current_ma(dxl2::decode_i16(data, kCurrentOffset));
  f.velocity_deg_s = xunits::velocity_deg_s(dxl2::decode_i32(data, kVelocityOffset)) *
                     static_cast<double>(spec.direction);
  f.position_deg = robot_.servo_to_joint_deg(
      module, xunits::ticks_to_deg(dxl2::decode_i32(data, kPositionOffset)));
  f.voltage_v = xunits::voltage_v(dxl2::decode_u16(data, kVoltageOffset));
  f.temperature_c = data[kTemperatureOffset];
  f.moving = std::abs(f.velocity_deg_s) > kMovingDegS;
  f.alert = dxl2::has_alert(error);
  if (f.alert) {
    ++f.alerts;
  } else {
    f.hardware_error = 0;  // cleared by a reboot
  }
  f.stale = false;
  f.ever_read = true;
  f.last_ok_s = now_s;
  answered_[module] = 1;
}

void DynamixelBus::mark_missing(std::size_t module) {
  feedback_[module].stale = true;
  ++feedback_[module].timeouts;
}

BusResult DynamixelBus::read_block_fast(double now_s) {
  tx_.clear();
  if (!dxl2::encode_fast_sync_read(kBlockAddress, kBlockLength, ids_, tx_)) {
    return {BusStatus::Fault, "cannot encode FAST_SYNC_READ"};
  }
  bool got_packet = false;
  const std::size_t reply_bytes = 8 + ids_.size() * (kBlockLength + 4);
  if (!transact(1, reply_timeout_s(reply_bytes, 1), [&](const dxl2::PacketView& p) {
        if (!p.is_fast_status() || !dxl2::split_fast_status(p, kBlockLength, blocks_)) return;
        got_packet = true;
        for (std::size_t b = 0; b < blocks_.size(); ++b) {
          const dxl2::FastStatusBlock& block = blocks_[b];
          if (!block.crc_ok) {
            // Its id is untrusted: blame the servo in that place of the request, if they line up.
            if (blocks_.size() == ids_.size()) ++feedback_[b].crc_errors;
            continue;
          }
          const std::size_t m = module_of(block.id);
          if (m < ids_.size() && block.data.size() == kBlockLength) {
            apply_block(m, block.error, block.data, now_s);
          }
        }
      })) {
    return fault("the bus failed: " + transport_name_);
  }
  // No message: this runs every tick, and a message longer than the string's small buffer would
  // allocate.
  if (!got_packet) return {BusStatus::Partial, {}};
  return BusResult::success();
}

BusResult DynamixelBus::read_block_sync(double now_s) {
  tx_.clear();
  if (!dxl2::encode_sync_read(kBlockAddress, kBlockLength, ids_, tx_)) {
    return {BusStatus::Fault, "cannot encode SYNC_READ"};
  }
  const std::size_t reply_bytes = ids_.size() * (kStatusOverhead + kBlockLength);
  if (!transact(ids_.size(), reply_timeout_s(reply_bytes, ids_.size()),
                [&](const dxl2::PacketView& p) {
                  if (p.is_fast_status() || p.params().size() != kBlockLength) return;
                  const std::size_t m = module_of(p.id);
                  if (m < ids_.size()) apply_block(m, p.error(), p.params(), now_s);
                })) {
    return fault("the bus failed: " + transport_name_);
  }
  return BusResult::success();
}

void DynamixelBus::read_hardware_errors() {
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!answered_[n] || !feedback_[n].alert) continue;
    if (read_one(n, xs::kHardwareErrorStatus, data_).ok() && !data_.empty()) {
      feedback_[n].hardware_error = data_[0];
    }
  }
}

BusResult DynamixelBus::read_feedback(double now_s) {
  if (!transport_ || !health_.connected) return {BusStatus::Fault, "the bus is not connected"};
  std::fill(answered_.begin(), answered_.end(), 0);
  BusResult r;
  bool done = false;
  bool fast_lost = false;
  if (using_fast_sync_read() && fast_backoff_ <= 0) {
    r = read_block_fast(now_s);
    if (r.status == BusStatus::Fault) return r;
    done = r.ok();
    fast_lost = !done;
    if (fast_lost) fast_backoff_ = kFastBackoffCycles;
  }
  if (!done) {
    if (fast_backoff_ > 0) --fast_backoff_;
    std::fill(answered_.begin(), answered_.end(), 0);
    r = read_block_sync(now_s);
    if (r.status == BusStatus::Fault) return r;
    // Every servo answered the SYNC_READ: the FAST reply was lost to noise or a late reply, not
    // to a silent servo, so FAST is tried again next cycle instead of 100 slower cycles.
    const bool everyone = std::find(answered_.begin(), answered_.end(), 0) == answered_.end();
    if (fast_lost && everyone) fast_backoff_ = 0;
  }
  std::vector<std::uint8_t>& missing = missing_;
  missing.clear();
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (!answered_[n]) {
      mark_missing(n);
      missing.push_back(ids_[n]);
    }
  }
  read_hardware_errors();
  // Which servos are missing is in their feedback (stale); a message would allocate every tick.
  if (!missing.empty()) return {BusStatus::Partial, {}};
  return BusResult::success();
}

BusResult DynamixelBus::reboot(std::size_t module) {
  if (module >= ids_.size()) return {BusStatus::Partial, "no such module"};
  if (!transport_ || !health_.connected) return {BusStatus::Fault, "the bus is not open"};
  tx_.clear();
  dxl2::encode_reboot(ids_[module], tx_);
  if (!transact(1, reply_timeout_s(kStatusOverhead, 1), [](const dxl2::PacketView&) {})) {
    return fault("the bus failed: " + transport_name_);
  }
  // The servo restarts: wait until it answers a PING again (up to 2 s).
  const double give_up = clock_() + 2.0;
  bool back = false;
  while (!back && clock_() < give_up) {
    tx_.clear();
    dxl2::encode_ping(ids_[module], tx_);
    if (!transact(1, 0.05, [&](const dxl2::PacketView& p) { back = p.id == ids_[module]; })) {
      return fault("the bus failed: " + transport_name_);
    }
  }
  if (!back)
    return {BusStatus::Partial,
            "id " + std::to_string(ids_[module]) + " did not come back after REBOOT"};
  // After REBOOT the RAM area is at its defaults: settings again, then goal = present so that
  // torque, when the operator arms, holds the pose.
  BusResult r = configure_servo(module);
  if (!r.ok()) return r;
  r = read_one(module, xs::kPresentPosition, data_);
  if (!r.ok()) return r;
  return write_one(module, xs::kGoalPosition,
                   static_cast<std::uint32_t>(dxl2::decode_i32(data_, 0)));
}

bool DynamixelBus::try_reconnect(double now_s) {
  if (transport_ && health_.connected) return true;
  if (now_s - last_reconnect_attempt_s_ < options_.reconnect_interval_s) return false;
  last_reconnect_attempt_s_ = now_s;
  transport_.reset();
  const ScanReport report = open();
  if (!health_.connected || report.servos_found == 0) {
    transport_.reset();
    health_.connected = false;
    return false;
  }
  ++health_.reconnects;
  configure();
  for (ServoFeedback& f : feedback_) f.stale = true;
  return health_.connected;
}

void DynamixelBus::close() {
  transport_.reset();
  health_.connected = false;
}

}  // namespace snake
