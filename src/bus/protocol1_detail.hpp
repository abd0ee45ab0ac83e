// Facts shared by the files of Protocol1Bus, and its transaction loop (private to src/bus).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bus_common.hpp"
#include "snake/bus/protocol1_bus.hpp"

namespace snake::protocol1_detail {

using bus_common::id_list;
using bus_common::kFactoryReturnDelayS;
using bus_common::kPatientReplyMarginS;
using bus_common::kScanAttempts;
using bus_common::micros;

/// Present Position (36) through Present Temperature (43): position, speed, load, voltage and
/// temperature in one READ.
inline constexpr std::uint8_t kBlockAddress = 36;
inline constexpr std::uint8_t kBlockLength = 8;
inline constexpr std::size_t kPositionOffset = 0;
inline constexpr std::size_t kSpeedOffset = 2;
inline constexpr std::size_t kLoadOffset = 4;
inline constexpr std::size_t kVoltageOffset = 6;
inline constexpr std::size_t kTemperatureOffset = 7;
/// A status packet without data: header, id, LEN, error, checksum.
inline constexpr std::size_t kStatusOverhead = dxl1::kOverheadBytes;
/// After a BULK_READ missed a servo, this many cycles of READs before trying BULK_READ again.
inline constexpr int kBulkBackoffCycles = 100;

}  // namespace snake::protocol1_detail

namespace snake {

template <typename OnStatus>
bool Protocol1Bus::transact(std::size_t expected, double timeout_s, OnStatus&& on_status) {
  // A late reply of an earlier transaction must not pass for this one's.
  transport_->discard_input();
  parser_.reset();
  // The previous packet (the goals' SYNC_WRITE) may still be on the wire: this one follows it.
  const double start = std::max(clock_(), wire_busy_until_s_);
  if (!usable() || transport_->write(tx_) != TransportStatus::Ok) return false;
  health_.bytes_sent += tx_.size();
  wire_busy_until_s_ = start + wire_s(tx_.size());
  ++health_.transactions;
  if (expected == 0) return true;
  const std::uint64_t checksum_before = parser_.stats().checksum_errors;
  const double deadline = start + timeout_s;
  std::size_t accepted = 0;
  while (accepted < expected) {
    const double remaining = deadline - clock_();
    if (remaining <= 0.0) break;
    std::size_t n = 0;
    const TransportStatus status = transport_->read(rx_, protocol1_detail::micros(remaining), n);
    if (status == TransportStatus::Disconnected || status == TransportStatus::Error) return false;
    health_.bytes_received += n;
    parser_.feed(std::span<const std::uint8_t>(rx_.data(), n), [&](const dxl1::PacketView& p) {
      if (accepted < expected && on_status(p)) {
        ++accepted;
        ++health_.replies;
      } else {
        ++health_.stray_replies;
      }
    });
  }
  health_.crc_errors += parser_.stats().checksum_errors - checksum_before;
  if (accepted < expected) ++health_.timeouts;
  return true;
}

}  // namespace snake
