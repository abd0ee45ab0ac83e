#include "snake/gait/gait_params.hpp"

#include <catch2/catch.hpp>

#include <cmath>

#include "test_robot.hpp"

using namespace snake;

TEST_CASE("Every number of a gait is a parameter with a path", "[gait]") {
  GaitSpec gait = testing::two_axis_gait({30, 45, 180, 0}, {30, 45, 180, 45});
  gait.axis(Axis::Lateral).extra.push_back({5, 90, 360, 0});
  Segment rear;
  rear.name = "rear";
  rear.axes[1].value[static_cast<std::size_t>(WaveKey::Offset)] = 3.0;
  gait.segments.push_back(rear);
  gait.corner_bend = CornerBend{};

  const std::vector<ParamRef> params = gait_params(gait);
  std::vector<std::string> paths;
  for (const ParamRef& p : params) paths.push_back(p.path);
  CHECK(paths.size() == 2 * kWaveKeyCount + 4 + 1 + 3);
  CHECK(paths.front() == "vertical.offset_deg");
  CHECK(std::find(paths.begin(), paths.end(), "lateral.phase_deg") != paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "lateral.component1.temporal_freq_deg_s") !=
        paths.end());
  CHECK(std::find(paths.begin(), paths.end(), "rear.lateral.offset_deg") != paths.end());
  CHECK(paths.back() == "corner_bend.modules_per_cycle");

  auto p = find_gait_param(gait, "lateral.amplitude_deg");
  REQUIRE(p);
  *p->value = 12.0;
  CHECK(gait.axis(Axis::Lateral).base.amplitude_deg == 12.0);
  CHECK_FALSE(find_gait_param(gait, "lateral.amplitude"));
}

TEST_CASE("A gait's declared range replaces the default range", "[gait]") {
  GaitSpec gait = testing::two_axis_gait({30, 45, 180, 0}, {30, 45, 180, 45});
  CHECK(find_gait_param(gait, "vertical.amplitude_deg")->range.max == 90.0);
  gait.tuning.emplace_back("vertical.amplitude_deg", ParamRange{0.0, 40.0, 2.0});
  const ParamRange r = find_gait_param(gait, "vertical.amplitude_deg")->range;
  CHECK(r.max == 40.0);
  CHECK(r.step == 2.0);
  CHECK(clamp_to_range(55.0, r) == 40.0);
  CHECK(clamp_to_range(-1.0, r) == 0.0);
}

TEST_CASE("clamp_to_range never returns NaN", "[gait][regression]") {
  // Defect 2's last line: std::clamp passed NaN straight through (every comparison is false).
  const ParamRange amplitude{0.0, 90.0, 1.0};
  const ParamRange offset{-90.0, 90.0, 1.0};
  const ParamRange positive{10.0, 20.0, 1.0};
  const ParamRange negative{-20.0, -10.0, 1.0};
  const double nan = std::nan("");
  CHECK(clamp_to_range(nan, amplitude) == 0.0);  // the in-range value nearest 0
  CHECK(clamp_to_range(nan, offset) == 0.0);
  CHECK(clamp_to_range(nan, positive) == 10.0);
  CHECK(clamp_to_range(nan, negative) == -10.0);
  CHECK(clamp_to_range(INFINITY, offset) == 90.0);
  CHECK(clamp_to_range(-INFINITY, offset) == -90.0);
  CHECK(clamp_to_range(12.5, positive) == 12.5);
  CHECK_FALSE(std::isnan(clamp_to_range(nan, ParamRange{nan, nan, 1.0})));
  CHECK(clamp_to_range(5.0, ParamRange{nan, 3.0, 1.0}) == 3.0);
}

TEST_CASE("param_range gives the declared range, else the default for the key", "[gait]") {
  GaitSpec gait = testing::two_axis_gait({30, 45, 180, 0}, {30, 45, 180, 45});
  gait.tuning.emplace_back("lateral.phase_deg", ParamRange{-90.0, 90.0, 5.0});
  CHECK(param_range(gait, "lateral.phase_deg").max == 90.0);
  CHECK(param_range(gait, "vertical.phase_deg").max == 180.0);
  CHECK(param_range(gait, "rear.vertical.temporal_freq_deg_s").max == 720.0);
}
