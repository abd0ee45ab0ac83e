#include "snake/bus/xseries_units.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

using namespace snake;
using Catch::Matchers::WithinAbs;

// Defect 11: `ticks - 2048` overflowed for the smallest int32 (a corrupt Present Position), and
// goal_ticks(NaN) cast NaN to an integer (undefined behaviour).

TEST_CASE("ticks_to_deg is exact for every int32, the extremes included", "[model]") {
  constexpr std::int32_t lo = std::numeric_limits<std::int32_t>::min();
  constexpr std::int32_t hi = std::numeric_limits<std::int32_t>::max();
  CHECK(xunits::ticks_to_deg(lo) == (static_cast<double>(lo) - 2048.0) * (360.0 / 4096.0));
  CHECK(xunits::ticks_to_deg(hi) == (static_cast<double>(hi) - 2048.0) * (360.0 / 4096.0));
  CHECK(xunits::ticks_to_deg(lo) < -1.8e8);
  CHECK(xunits::ticks_to_deg(2048) == 0.0);
  CHECK_THAT(xunits::ticks_to_deg(3072), WithinAbs(90.0, 1e-12));
}

TEST_CASE("goal_ticks is defined for every double: NaN gives the centre, infinities clamp",
          "[model]") {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr double inf = std::numeric_limits<double>::infinity();
  CHECK(xunits::goal_ticks(nan) == 2048u);
  CHECK(xunits::goal_ticks(-nan) == 2048u);
  CHECK(xunits::goal_ticks(inf) == 4095u);
  CHECK(xunits::goal_ticks(-inf) == 0u);
  CHECK(xunits::goal_ticks(1e308) == 4095u);
  CHECK(xunits::goal_ticks(-1e308) == 0u);
  CHECK(xunits::goal_ticks(std::numeric_limits<double>::denorm_min()) == 2048u);
  CHECK(xunits::goal_ticks(90.0) == 3072u);
  CHECK(xunits::goal_ticks(-180.0) == 0u);
  CHECK(xunits::goal_ticks(179.99) == 4095u);
}

TEST_CASE("checked_goal_ticks refuses non-finite angles and clamps finite ones", "[model]") {
  CHECK_FALSE(xunits::checked_goal_ticks(std::numeric_limits<double>::quiet_NaN()).has_value());
  CHECK_FALSE(xunits::checked_goal_ticks(std::numeric_limits<double>::infinity()).has_value());
  CHECK_FALSE(xunits::checked_goal_ticks(-std::numeric_limits<double>::infinity()).has_value());
  CHECK(xunits::checked_goal_ticks(1e300) == std::uint32_t{4095});
  CHECK(xunits::checked_goal_ticks(-45.0) == std::uint32_t{1536});
}

TEST_CASE("Profile units are at least 1 and at most the range top, NaN included", "[model]") {
  CHECK(xunits::profile_velocity_units(std::numeric_limits<double>::quiet_NaN()) == 1u);
  CHECK(xunits::profile_velocity_units(-5.0) == 1u);
  CHECK(xunits::profile_velocity_units(1e300) == 32767u);
  CHECK(xunits::profile_velocity_units(240.0) == 175u);  // 240 / 1.374
  CHECK(xunits::profile_acceleration_units(std::numeric_limits<double>::infinity()) == 32767u);
  CHECK(xunits::profile_acceleration_units(3000.0) == 140u);  // 3000 / 21.4577
}
