// The Protocol 1.0 bus's per-cycle read: one READ of 36..43 per servo, or one BULK_READ on MX,
// each reply turned into ServoFeedback (the status error byte into hardware_error and alert).
#include <algorithm>

#include "protocol1_detail.hpp"
#include "snake/bus/protocol1_bus.hpp"

namespace snake {

using namespace protocol1_detail;

namespace {
constexpr double kMovingDegS = 1.5;
}  // namespace

void Protocol1Bus::apply_block(std::size_t module, std::uint8_t error,
                               std::span<const std::uint8_t> data, double now_s) {
  ServoFeedback& f = feedback_[module];
  answered_[module] = 1;
  const auto ticks = static_cast<std::int32_t>(dxl1::decode_u16(data, kPositionOffset));
  raw_ticks_[module] = ticks;
  const std::uint16_t load_raw = dxl1::decode_u16(data, kLoadOffset);
  const std::uint16_t speed_raw = dxl1::decode_u16(data, kSpeedOffset);
  // Beyond 10 bits and the direction bit, or past the model's range: not a reading.
  if (!model_.plausible_position(ticks) || load_raw > 0x7FF || speed_raw > 0x7FF) {
    f.implausible = true;
    f.stale = true;
    return;
  }
  f.implausible = false;
  f.current_sensed = false;
  f.current_ma = 0.0;
  // Positive is counter-clockwise on the wire, as a positive angle is.
  const int load = dxl1::decode_signed10(load_raw);
  f.load_percent = model_.load_percent(static_cast<std::int16_t>(load)).value_or(0.0);
  const int speed = dxl1::decode_signed10(speed_raw);
  f.velocity_deg_s = speed * model_.units.deg_s_per_velocity_unit() *
                     static_cast<double>(robot_.modules[module].direction);
  f.position_deg = joint_deg(module, ticks);
  f.voltage_v = data[kVoltageOffset] * model_.units.voltage_v_per_unit;
  f.temperature_c = data[kTemperatureOffset];
  f.moving = std::abs(f.velocity_deg_s) > kMovingDegS;
  // Input voltage, overheating and overload sit at the bits the X-series Hardware Error Status
  // uses, so the console names them the same way on both protocols. They are the servo's present
  // state (no latch, no register to read): the flag clears with the condition.
  f.hardware_error = static_cast<std::uint8_t>(error & dxl1::error_bit::kHardware);
  f.alert = f.hardware_error != 0;
  if (f.alert) ++f.alerts;
  // An error the Alarm Shutdown lists has made the firmware cut torque.
  if ((f.hardware_error & model_.factory.shutdown) != 0) f.torque_enabled = false;
  f.stale = false;
  f.ever_read = true;
  f.last_ok_s = now_s;
}

bool Protocol1Bus::read_servo(std::size_t module, double now_s) {
  tx_.clear();
  dxl1::encode_read(ids_[module], kBlockAddress, kBlockLength, tx_);
  const std::uint8_t id = ids_[module];
  return transact(1, reply_timeout_s(kStatusOverhead + kBlockLength, 1),
                  [&](const dxl1::PacketView& p) {
                    if (p.id != id || p.params.size() != kBlockLength) return false;
                    apply_block(module, p.error(), p.params, now_s);
                    return true;
                  });
}

bool Protocol1Bus::read_bulk(double now_s) {
  bulk_.clear();
  for (std::uint8_t id : ids_) bulk_.push_back({id, kBlockAddress, kBlockLength});
  tx_.clear();
  if (!dxl1::encode_bulk_read(bulk_, tx_)) return true;  // too many servos: READs only
  const std::size_t reply_bytes = ids_.size() * (kStatusOverhead + kBlockLength);
  return transact(ids_.size(), reply_timeout_s(reply_bytes, ids_.size()),
                  [&](const dxl1::PacketView& p) {
                    if (p.params.size() != kBlockLength) return false;
                    const std::size_t m = module_of(p.id);
                    // A second reply from one id is not a reading of another servo.
                    if (m >= ids_.size() || answered_[m]) return false;
                    apply_block(m, p.error(), p.params, now_s);
                    return true;
                  });
}

BusResult Protocol1Bus::read_all(double now_s) {
  std::fill(answered_.begin(), answered_.end(), 0);
  if (using_bulk_read()) {
    if (!read_bulk(now_s)) return fault("the bus failed: " + transport_name_);
    const bool everyone = std::find(answered_.begin(), answered_.end(), 0) == answered_.end();
    // In a BULK_READ each servo waits for the reply before its own: one silent servo silences
    // those after it. READs until it is back, so that it costs the others nothing.
    if (!everyone) bulk_backoff_ = kBulkBackoffCycles;
  } else if (bulk_backoff_ > 0) {
    --bulk_backoff_;
  }
  bool missing = false;
  for (std::size_t n = 0; n < ids_.size(); ++n) {
    if (answered_[n]) continue;
    const std::uint64_t damaged_before = parser_.stats().checksum_errors;
    if (!read_servo(n, now_s)) return fault("the bus failed: " + transport_name_);
    if (parser_.stats().checksum_errors > damaged_before) ++feedback_[n].crc_errors;
    if (!answered_[n]) {
      feedback_[n].stale = true;  // the last good values stay, marked stale
      ++feedback_[n].timeouts;
      missing = true;
    }
  }
  // Which servos are missing is in their feedback; a message would allocate every tick.
  if (missing) return {BusStatus::Partial, {}};
  return BusResult::success();
}

BusResult Protocol1Bus::read_feedback(double now_s) {
  last_now_s_ = now_s;
  if (!health_.connected) return {BusStatus::Fault, "the bus is not connected"};
  return read_all(now_s);
}

}  // namespace snake
