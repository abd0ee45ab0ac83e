// Facts shared by the two halves of DynamixelBus (dynamixel_bus.cpp, dynamixel_steps.cpp).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "snake/bus/dynamixel_bus.hpp"
#include "snake/model/servo_model.hpp"

namespace snake::dynamixel_detail {

/// Present Current (126) through Present Temperature (146): everything the console shows, in one
/// contiguous block so one read per cycle gets it all.
inline constexpr const ControlTable& kTable = kXSeriesControlTable;
inline constexpr std::uint16_t kBlockAddress = kTable.present_current.address;
inline constexpr std::uint16_t kBlockLength = static_cast<std::uint16_t>(
    kTable.present_temperature.address + kTable.present_temperature.size - kBlockAddress);
inline constexpr std::size_t kCurrentOffset = kTable.present_current.address - kBlockAddress;
inline constexpr std::size_t kVelocityOffset = kTable.present_velocity.address - kBlockAddress;
inline constexpr std::size_t kPositionOffset = kTable.present_position.address - kBlockAddress;
inline constexpr std::size_t kVoltageOffset = kTable.present_input_voltage.address - kBlockAddress;
inline constexpr std::size_t kTemperatureOffset =
    kTable.present_temperature.address - kBlockAddress;
static_assert(kBlockAddress == 126 && kBlockLength == 21, "the X-series feedback block");

inline constexpr std::size_t kStatusOverhead = 11;  ///< header, id, LEN, 0x55, ERR, CRC
inline constexpr std::size_t kPingReplyBytes = kStatusOverhead + 3;
/// The factory Return Delay Time (500 us): a servo not yet scanned may still have it.
inline constexpr double kFactoryReturnDelayS = 250 * 2e-6;
inline constexpr std::uint8_t kPositionMode = 3;
inline constexpr std::uint8_t kUnknownMode = 0xFF;
/// A lost reply is asked for again this often before the servo counts as not answering.
inline constexpr int kScanAttempts = 3;
/// The reply margin of the start-up scan's second, patient pass over servos that did not answer
/// the quick one: a loaded machine or a USB adapter's latency timer can delay a reply tens of
/// milliseconds. A servo that is really absent costs three of these more at start-up.
inline constexpr double kPatientReplyMarginS = 0.05;

/// Position mode (3), the only one the console runs, reports one turn: 0..4095 ticks. Goal
/// Position cannot take anything else either, so a present position outside it (a corrupted
/// reply, a servo in another mode) is a pose that cannot be held.
inline constexpr std::int32_t kMinPlausibleTicks = 0;
inline constexpr std::int32_t kMaxPlausibleTicks = 4095;
constexpr bool plausible_ticks(std::int32_t ticks) {
  return ticks >= kMinPlausibleTicks && ticks <= kMaxPlausibleTicks;
}

inline std::chrono::microseconds micros(double seconds) {
  return std::chrono::microseconds(static_cast<std::int64_t>(std::ceil(seconds * 1e6)));
}

/// Whether a servo of this model number and firmware answers FAST_SYNC_READ (the model table
/// says from which firmware; a model the table does not know is not trusted with it).
inline bool supports_fast_read(std::uint16_t model, std::uint8_t firmware) {
  const ServoModelInfo* info = servo_model_numbered(model);
  return info != nullptr && info->supports_fast_read(firmware);
}

/// "0.5", "2.54", "nan": a setting as the operator wrote it, for messages.
inline std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", s);
  return text;
}

inline std::string id_list(const std::vector<std::uint8_t>& ids) {
  std::string out;
  for (std::uint8_t id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

}  // namespace snake::dynamixel_detail

namespace snake {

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
  // Only replies the handler accepts count: a late reply of the previous cycle that arrives
  // after discard_input() must not end the wait before the reply this request asked for.
  std::size_t accepted = 0;
  while (accepted < expected) {
    const double remaining = deadline - clock_();
    if (remaining <= 0.0) break;
    std::size_t n = 0;
    const TransportStatus status = transport_->read(rx_, dynamixel_detail::micros(remaining), n);
    if (status == TransportStatus::Disconnected || status == TransportStatus::Error) return false;
    parser_.feed(std::span<const std::uint8_t>(rx_.data(), n), [&](const dxl2::PacketView& p) {
      if (accepted < expected && on_status(p)) {
        ++accepted;
        ++health_.replies;
      } else {
        ++health_.stray_replies;
      }
    });
  }
  health_.crc_errors += parser_.stats().crc_errors - crc_before;
  if (accepted < expected) ++health_.timeouts;
  return true;
}

}  // namespace snake
