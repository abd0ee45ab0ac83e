// What both Dynamixel protocols' buses share (private to src/bus): scan patience, the factory
// Return Delay Time, timeout conversion and id lists for messages.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace snake::bus_common {

/// The factory Return Delay Time (500 us): a servo not yet scanned may still have it.
inline constexpr double kFactoryReturnDelayS = 250 * 2e-6;
/// A lost reply is asked for again this often before the servo counts as not answering.
inline constexpr int kScanAttempts = 3;
/// The reply margin of the start-up scan's second, patient pass over servos that did not answer
/// the quick one: a loaded machine or a USB adapter's latency timer can delay a reply tens of
/// milliseconds. A servo that is really absent costs three of these more at start-up.
inline constexpr double kPatientReplyMarginS = 0.05;

/// A timeout for Transport::read, rounded up so that it never ends before the deadline.
inline std::chrono::microseconds micros(double seconds) {
  return std::chrono::microseconds(static_cast<std::int64_t>(std::ceil(seconds * 1e6)));
}

/// "1, 5, 9": servo ids for a message.
inline std::string id_list(const std::vector<std::uint8_t>& ids) {
  std::string out;
  for (std::uint8_t id : ids) out += (out.empty() ? "" : ", ") + std::to_string(id);
  return out;
}

}  // namespace snake::bus_common
