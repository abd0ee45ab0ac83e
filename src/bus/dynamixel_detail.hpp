// Facts shared by the parts of DynamixelBus (dynamixel_bus.cpp, dynamixel_feedback.cpp,
// dynamixel_scan.cpp, dynamixel_recovery.cpp, dynamixel_inspect.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "bus_common.hpp"
#include "snake/bus/dynamixel_bus.hpp"
#include "snake/model/servo_model.hpp"

namespace snake::dynamixel_detail {

using bus_common::id_list;
using bus_common::kFactoryReturnDelayS;
using bus_common::kPatientReplyMarginS;
using bus_common::kScanAttempts;
using bus_common::micros;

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

/// Compact feedback: the items the loop needs mapped into Indirect Data 1.., so one read returns
/// only them. The fast part is read every cycle: Present Position, Present Current and Present
/// Input Voltage (a servo that answers is powered, so a voltage of 0 says its mapping is gone:
/// after a brown-out reboot Indirect Data is plain storage again, and its zeros would pass for
/// a position). The slow part follows it and is read with it every slow_feedback_period_s and
/// after an Alert: Present Temperature, Hardware Error Status, Present Velocity.
struct IndirectSlot {
  ControlItem item;
  std::size_t offset;  ///< where the item's bytes start in Indirect Data
};
inline constexpr IndirectSlot kCompactPosition{kTable.present_position, 0};
inline constexpr IndirectSlot kCompactCurrent{kTable.present_current, 4};
inline constexpr IndirectSlot kCompactVoltage{kTable.present_input_voltage, 6};
inline constexpr IndirectSlot kCompactTemperature{kTable.present_temperature, 8};
inline constexpr IndirectSlot kCompactHardwareError{kTable.hardware_error_status, 9};
inline constexpr IndirectSlot kCompactVelocity{kTable.present_velocity, 10};
inline constexpr std::array<IndirectSlot, 6> kCompactSlots{
    kCompactPosition,    kCompactCurrent,       kCompactVoltage,
    kCompactTemperature, kCompactHardwareError, kCompactVelocity};
inline constexpr std::uint16_t kCompactFastLength = 8;
inline constexpr std::uint16_t kCompactFullLength = 14;
inline constexpr std::uint16_t kCompactAddress = kTable.indirect_data_1.address;
static_assert(kCompactFullLength <= kTable.indirect_count, "the layout fits Indirect Data 1..28");

/// The Indirect Address values the compact layout needs, Indirect Address 1 first: each slot's
/// item bytes in order, little-endian pairs, as written to address 168 in one WRITE.
inline std::array<std::uint8_t, 2 * kCompactFullLength> compact_indirect_addresses() {
  std::array<std::uint8_t, 2 * kCompactFullLength> out{};
  for (const IndirectSlot& slot : kCompactSlots) {
    for (std::size_t b = 0; b < slot.item.size; ++b) {
      const auto address = static_cast<std::uint16_t>(slot.item.address + b);
      out[2 * (slot.offset + b)] = static_cast<std::uint8_t>(address & 0xFF);
      out[2 * (slot.offset + b) + 1] = static_cast<std::uint8_t>(address >> 8);
    }
  }
  return out;
}

/// Indirect Address 1..14 as one span of the table (read and written whole).
inline constexpr ControlItem kIndirectMap{kTable.indirect_address_1.address,
                                          2 * kCompactFullLength};

// A servo job's reads, one short transaction each. A reply that comes after its read gave up
// (a loaded machine, a USB adapter's latency timer) is asked for again, and the servo then
// answers twice: one of the two arrives after the read was answered, during the job's next
// transaction. A status packet does not say which read it answers, only the servo's id and the
// number of bytes, and the bus accepts the first that fits. So no two reads that one job can
// make have replies of the same length: a late reply of one is discarded by every other as a
// stray, however late it comes. (Draining the line after a lost reply would only wait a bounded
// time for an unbounded delay; two reads of one byte in a row, Operating Mode then Torque
// Enable, took a late mode 3 for torque on and a limp servo for one holding a pose.)

/// Return Delay Time and Operating Mode in one READ: ID, Baud Rate, Return Delay Time, Drive
/// Mode, Operating Mode (7..11). Five bytes, not the three of 9..11: a PING reply has three.
inline constexpr ControlItem kSettings{
    kTable.id.address,
    static_cast<std::uint16_t>(kTable.operating_mode.address + 1 - kTable.id.address)};
inline constexpr std::size_t kSettingsReturnDelay =
    kTable.return_delay_time.address - kSettings.address;
inline constexpr std::size_t kSettingsOperatingMode =
    kTable.operating_mode.address - kSettings.address;
/// The read-back of a written mapping: Indirect Address 1..15, one entry longer than the read
/// that decided to write it (the first 28 bytes are compared).
inline constexpr ControlItem kIndirectVerify{kIndirectMap.address,
                                             static_cast<std::uint16_t>(kIndirectMap.size + 2)};
/// PING reply parameters: Model Number, Firmware Version.
inline constexpr std::size_t kPingParams = 3;
/// Reply lengths of the reads of one job, in step order: PING, settings, Torque Enable, Goal
/// Position (a scan), Indirect Address and its read-back (configure). Present Position (after
/// a REBOOT) shares Goal Position's four bytes but never a job: Goal Position is read by scans
/// only, Present Position by the post-REBOOT setup only (applies()).
inline constexpr std::array<std::size_t, 6> kJobReads{
    kPingParams,       kSettings.size,      kTable.torque_enable.size, kTable.goal_position.size,
    kIndirectMap.size, kIndirectVerify.size};
constexpr bool all_distinct(const std::array<std::size_t, 6>& lengths) {
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    for (std::size_t j = i + 1; j < lengths.size(); ++j) {
      if (lengths[i] == lengths[j]) return false;
    }
  }
  return true;
}
static_assert(all_distinct(kJobReads), "a late reply of one job read could pass for another's");
static_assert(kTable.present_position.size == kTable.goal_position.size && kSettings.size == 5 &&
                  kSettingsReturnDelay == 2 && kSettingsOperatingMode == 4,
              "the job reads as described above");

inline constexpr std::size_t kStatusOverhead = 11;  ///< header, id, LEN, 0x55, ERR, CRC
inline constexpr std::size_t kPingReplyBytes = kStatusOverhead + 3;
inline constexpr std::uint8_t kPositionMode = 3;
inline constexpr std::uint8_t kUnknownMode = 0xFF;

/// Position mode (3), the only one the console runs, reports one turn: 0..4095 ticks. Goal
/// Position cannot take anything else either, so a present position outside it (a corrupted
/// reply, a servo in another mode) is a pose that cannot be held.
inline constexpr std::int32_t kMinPlausibleTicks = 0;
inline constexpr std::int32_t kMaxPlausibleTicks = 4095;
constexpr bool plausible_ticks(std::int32_t ticks) {
  return ticks >= kMinPlausibleTicks && ticks <= kMaxPlausibleTicks;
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
    health_.bytes_received += n;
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
