#pragma once

#include <cmath>
#include <cstdint>

/// Dynamixel X-series units, converted here and nowhere else: the rest of the program sees
/// degrees, degrees per second, milliamperes, volts and degrees C.
namespace snake::xunits {

inline constexpr double kDegPerTick = 360.0 / 4096.0;  ///< 0.088 deg
inline constexpr std::int32_t kCentreTick = 2048;      ///< a servo angle of 0 deg
inline constexpr double kMilliampPerUnit = 2.69;
inline constexpr double kRpmPerVelocityUnit = 0.229;
inline constexpr double kDegSPerVelocityUnit = kRpmPerVelocityUnit * 6.0;  ///< 1.374 deg/s
/// Profile Acceleration: 214.577 rev/min^2 = 214.577 * 360 / 3600 deg/s^2.
inline constexpr double kDegS2PerAccelUnit = 214.577 * 360.0 / 3600.0;
inline constexpr double kVoltPerUnit = 0.1;

/// Goal Position for a servo angle (degrees), limited to one turn (0..4095).
inline std::uint32_t goal_ticks(double servo_deg) {
  const double ticks = std::round(servo_deg / kDegPerTick) + kCentreTick;
  return static_cast<std::uint32_t>(ticks < 0.0 ? 0.0 : (ticks > 4095.0 ? 4095.0 : ticks));
}
inline double ticks_to_deg(std::int32_t ticks) {
  return (ticks - kCentreTick) * kDegPerTick;
}
inline double current_ma(std::int16_t units) {
  return units * kMilliampPerUnit;
}
inline double velocity_deg_s(std::int32_t units) {
  return units * kDegSPerVelocityUnit;
}
inline double voltage_v(std::uint16_t units) {
  return units * kVoltPerUnit;
}

/// Profile Velocity units for a joint speed (at least 1: 0 would mean "no profile").
inline std::uint32_t profile_velocity_units(double deg_s) {
  const double u = std::round(deg_s / kDegSPerVelocityUnit);
  return static_cast<std::uint32_t>(u < 1.0 ? 1.0 : u);
}
inline std::uint32_t profile_acceleration_units(double deg_s2) {
  const double u = std::round(deg_s2 / kDegS2PerAccelUnit);
  return static_cast<std::uint32_t>(u < 1.0 ? 1.0 : u);
}

}  // namespace snake::xunits
