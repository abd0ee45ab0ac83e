#pragma once

#include <numbers>

namespace snake {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;

constexpr double deg_to_rad(double deg) {
  return deg * kRadPerDeg;
}
constexpr double rad_to_deg(double rad) {
  return rad * kDegPerRad;
}

}  // namespace snake
