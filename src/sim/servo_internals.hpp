// Internals shared by the simulated servo's files: a model's item layout, its table codec and
// the simulator's units and constants. Private to src/sim.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string_view>
#include <vector>

#include "snake/bus/protocol.hpp"
#include "snake/model/servo_model.hpp"
#include "snake/sim/simulated_servo.hpp"

namespace snake::sim {

namespace detail {

enum class Access : std::uint8_t { Reserved, ReadOnly, Eeprom, Ram };

/// One control-table item of a model: where, how wide, who may write it, its range and its
/// factory value.
struct Item {
  std::uint16_t address = 0;
  std::uint16_t size = 1;
  Access access = Access::Ram;
  bool is_signed = false;
  std::int64_t min = 0;
  std::int64_t max = 0;
  std::int64_t initial = 0;
};

struct ModelLayout {
  const ServoModelInfo* spec = nullptr;
  std::vector<Item> items;
  std::array<std::int16_t, kControlTableSize> item_at{};  // index into items, or -1
};

}  // namespace detail

namespace internal {

using detail::Access;
using detail::Item;
using detail::ModelLayout;
/// Every model simulated has the X-series layout (checked by model_named()).
inline constexpr const ControlTable& xs = kXSeriesControlTable;

// Units of the control table: the X-series units of the servo-model table.
inline constexpr ServoUnits kUnits{};
inline constexpr double kTicksPerRev = kUnits.ticks_per_rev;
inline constexpr double kVelocityUnitTicksS = kUnits.velocity_rpm_per_unit * kTicksPerRev / 60.0;
inline constexpr double kAccelUnitTicksS2 = kUnits.accel_rev_min2_per_unit * kTicksPerRev / 3600.0;
inline constexpr double kWatchdogUnitS = kUnits.bus_watchdog_s_per_unit;
inline constexpr double kReturnDelayUnitS = kUnits.return_delay_s_per_unit;

// The model's constants (see the class comment).
inline constexpr double kMaxStepS = 0.001;   // internal step while anything moves
inline constexpr double kRestStepS = 0.010;  // at rest only the slow thermal state changes
inline constexpr double kFollowingLagS = 0.015;
inline constexpr double kMotorAccelTicksS2 = 40000.0;
inline constexpr double kAccelMaPerTickS2 = 0.0044;  // ~0.05 mA per deg/s^2
inline constexpr double kErrorMaPerTick = 4.0;       // ~45 mA per degree of following error
inline constexpr double kNoiseMa = 4.0;
inline constexpr double kHeatCPerA2S = 0.1;
inline constexpr double kCoolingTauS = 300.0;
inline constexpr double kForcedHeatCPerS = 25.0;
inline constexpr double kForcedOvershootC = 2.0;
inline constexpr double kOverloadS = 1.0;
inline constexpr double kInPositionTicks = 20.0;

inline constexpr std::uint8_t kWatchdogTripped = 0xFF;
inline constexpr std::int64_t kI32Min = std::numeric_limits<std::int32_t>::min();
inline constexpr std::int64_t kI32Max = std::numeric_limits<std::int32_t>::max();

/// The table entry named `name`, checked to have the X-series layout; throws
/// std::invalid_argument for an unknown name or another layout.
const ServoModelInfo& model_named(std::string_view name);
/// The item layout of `model`, built once per model of the table.
const ModelLayout& layout_for(const ServoModelInfo& model);

/// The item of `size` bytes at `address`, little-endian, sign-extended when `is_signed`.
inline std::int64_t get(std::span<const std::uint8_t> table, std::uint16_t address,
                        std::uint16_t size, bool is_signed) {
  std::uint64_t raw = 0;
  for (std::uint16_t b = 0; b < size; ++b) {
    raw |= static_cast<std::uint64_t>(table[address + b]) << (8 * b);
  }
  if (is_signed && size < 8) {
    const std::uint64_t sign = std::uint64_t{1} << (8 * size - 1);
    if ((raw & sign) != 0) raw |= ~((sign << 1) - 1);
  }
  return static_cast<std::int64_t>(raw);
}

inline void put(std::span<std::uint8_t> table, std::uint16_t address, std::uint16_t size,
                std::int64_t value) {
  const auto raw = static_cast<std::uint64_t>(value);
  for (std::uint16_t b = 0; b < size; ++b) {
    table[address + b] = static_cast<std::uint8_t>((raw >> (8 * b)) & 0xFF);
  }
}

inline std::int64_t round_to(double value, std::int64_t lo, std::int64_t hi) {
  return std::clamp(static_cast<std::int64_t>(std::llround(value)), lo, hi);
}

}  // namespace internal
}  // namespace snake::sim
