#pragma once

#include <cmath>
#include <cstdint>
#include <optional>

#include "snake/model/servo_model.hpp"

/// Dynamixel X-series units for the bus code: thin views of the servo-model table's X-series
/// units (model/servo_model.hpp), so that the rest of the program sees degrees, degrees per
/// second, milliamperes, volts and degrees C. Every function is defined for every input.
namespace snake::xunits {

inline constexpr ServoUnits kUnits{};
inline constexpr ServoRanges kRanges{};

inline constexpr double kDegPerTick = kUnits.deg_per_tick();     ///< 0.088 deg
inline constexpr std::int32_t kCentreTick = kUnits.centre_tick;  ///< a servo angle of 0 deg
inline constexpr std::int32_t kMinTick = kRanges.position_min_ticks;
inline constexpr std::int32_t kMaxTick = kRanges.position_max_ticks;
inline constexpr double kMilliampPerUnit = kUnits.current_ma_per_unit;
inline constexpr double kRpmPerVelocityUnit = kUnits.velocity_rpm_per_unit;
inline constexpr double kDegSPerVelocityUnit = kUnits.deg_s_per_velocity_unit();  ///< 1.374 deg/s
/// Profile Acceleration: 214.577 rev/min^2 = 214.577 * 360 / 3600 deg/s^2.
inline constexpr double kDegS2PerAccelUnit = kUnits.deg_s2_per_accel_unit();
inline constexpr double kVoltPerUnit = kUnits.voltage_v_per_unit;

/// Goal Position for a servo angle (degrees), clamped to one turn (0..4095); nothing for a
/// non-finite angle, which is refused (there is no position to clamp NaN to).
inline std::optional<std::uint32_t> checked_goal_ticks(double servo_deg) {
  if (!std::isfinite(servo_deg)) return std::nullopt;
  const double ticks = std::round(servo_deg / kDegPerTick) + kCentreTick;
  return static_cast<std::uint32_t>(ticks < kMinTick ? kMinTick
                                                     : (ticks > kMaxTick ? kMaxTick : ticks));
}
/// As checked_goal_ticks(), total: +-infinity clamp to the ends of the range and NaN gives the
/// centre tick. Defined, not meaningful for NaN: code that may see one uses checked_goal_ticks()
/// and refuses the write.
inline std::uint32_t goal_ticks(double servo_deg) {
  if (std::isnan(servo_deg)) return static_cast<std::uint32_t>(kCentreTick);
  if (std::isinf(servo_deg)) return static_cast<std::uint32_t>(servo_deg > 0 ? kMaxTick : kMinTick);
  return *checked_goal_ticks(servo_deg);
}
/// Servo angle of a position; exact for every int32 (the subtraction is done in double).
inline double ticks_to_deg(std::int32_t ticks) {
  return (static_cast<double>(ticks) - static_cast<double>(kCentreTick)) * kDegPerTick;
}
/// Present Current in mA (models with a current sensor; see ServoModelInfo::current_ma).
inline double current_ma(std::int16_t units) {
  return units * kMilliampPerUnit;
}
inline double velocity_deg_s(std::int32_t units) {
  return units * kDegSPerVelocityUnit;
}
inline double voltage_v(std::uint16_t units) {
  return units * kVoltPerUnit;
}

/// Profile Velocity units for a joint speed: at least 1 (0 would mean "no profile"), at most the
/// range top; a non-finite speed gives 1, the slowest profile.
inline std::uint32_t profile_velocity_units(double deg_s) {
  const double u = std::round(deg_s / kDegSPerVelocityUnit);
  if (!(u >= 1.0)) return 1;
  return static_cast<std::uint32_t>(u > kRanges.profile_max ? kRanges.profile_max : u);
}
inline std::uint32_t profile_acceleration_units(double deg_s2) {
  const double u = std::round(deg_s2 / kDegS2PerAccelUnit);
  if (!(u >= 1.0)) return 1;
  return static_cast<std::uint32_t>(u > kRanges.profile_max ? kRanges.profile_max : u);
}

}  // namespace snake::xunits
